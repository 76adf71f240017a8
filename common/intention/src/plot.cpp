#include "intention/plot.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <png.h>

namespace pbi::intention {

void Image::set(int x, int y, uint8_t r, uint8_t g, uint8_t b)
{
    if (x < 0 || y < 0 || x >= width || y >= height) {
        return;
    }
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
}

Expected<bool> write_png(const std::string& path, const Image& image)
{
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        return Error{path + ": cannot open for writing: " + std::strerror(errno)};
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        return Error{path + ": libpng could not start"};
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        return Error{path + ": libpng failed while writing"};
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
        png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3);
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(f) != 0) {
        return Error{path + ": cannot finish writing: " + std::strerror(errno)};
    }
    return true;
}

Image trellis_image(const std::vector<std::vector<double>>& scores, double lo, double hi, int cell_x, int cell_y,
                    const std::vector<std::size_t>& program_rows)
{
    const int steps = static_cast<int>(scores.size());
    const int states = scores.empty() ? 1 : static_cast<int>(scores.front().size());
    const int margin = 4;
    Image img(margin + steps * cell_x, states * cell_y, 255);
    for (int t = 0; t < steps; ++t) {
        for (int i = 0; i < states && i < static_cast<int>(scores[t].size()); ++i) {
            double v = (scores[t][i] - lo) / (hi - lo);
            v = std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0);
            const auto g = static_cast<uint8_t>(std::lround(255 * v));
            for (int dy = 0; dy < cell_y; ++dy) {
                for (int dx = 0; dx < cell_x; ++dx) {
                    img.set(margin + t * cell_x + dx, i * cell_y + dy, g, g, g);
                }
            }
        }
    }
    for (std::size_t r : program_rows) {
        for (int x = 0; x < margin - 1; ++x) {
            img.set(x, static_cast<int>(r) * cell_y, 200, 0, 0);
        }
    }
    return img;
}

Image trajectory_image(const robot::World& world, const std::vector<Observation>& poses, double ppm)
{
    return trajectory_image(world, std::vector<std::vector<Observation>>{poses}, ppm);
}

Image trajectory_image(const robot::World& world, const std::vector<std::vector<Observation>>& runs, double ppm)
{
    const auto& room = world.room;
    const int w = static_cast<int>(std::ceil((room.max.x - room.min.x) * ppm)) + 1;
    const int h = static_cast<int>(std::ceil((room.max.y - room.min.y) * ppm)) + 1;
    Image img(w, h, 255);
    auto px = [&](double x) { return static_cast<int>(std::lround((x - room.min.x) * ppm)); };
    auto py = [&](double y) { return h - 1 - static_cast<int>(std::lround((y - room.min.y) * ppm)); };
    for (const auto& b : world.obstacles) {
        for (int x = px(b.min.x); x <= px(b.max.x); ++x) {
            for (int y = py(b.max.y); y <= py(b.min.y); ++y) {
                img.set(x, y, 160, 160, 160);
            }
        }
    }
    for (int x = 0; x < w; ++x) {
        img.set(x, 0, 0, 0, 0);
        img.set(x, h - 1, 0, 0, 0);
    }
    for (int y = 0; y < h; ++y) {
        img.set(0, y, 0, 0, 0);
        img.set(w - 1, y, 0, 0, 0);
    }
    for (const auto& poses : runs) {
    const std::size_t n = poses.size();
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double f = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0;
        const auto r = static_cast<uint8_t>(255 * f), b = static_cast<uint8_t>(255 * (1 - f));
        const double x0 = poses[i].x, y0 = poses[i].y, x1 = poses[i + 1].x, y1 = poses[i + 1].y;
        const int seg = std::max(1, static_cast<int>(std::hypot(x1 - x0, y1 - y0) * ppm * 2));
        for (int s = 0; s <= seg; ++s) {
            const double a = static_cast<double>(s) / seg;
            img.set(px(x0 + a * (x1 - x0)), py(y0 + a * (y1 - y0)), r, 0, b);
        }
    }
    }
    return img;
}

}  // namespace pbi::intention
