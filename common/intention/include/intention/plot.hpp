// PNG pictures of recognition, for people to look at (thesis Figure 23): the trellis
// of delta_t(i) as an image, time along x, states down y with s00 in the top row,
// white the highest score; and an observation sequence drawn in its room.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intention/model.hpp"
#include "robot/world.hpp"

namespace pbi::intention {

// An RGB image, row-major, 3 bytes a pixel.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgb;
    Image(int w, int h, uint8_t fill = 255) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, fill) {}
    void set(int x, int y, uint8_t r, uint8_t g, uint8_t b);
};

// Writes `image` as an 8-bit RGB PNG; the error names the file and what failed.
Expected<bool> write_png(const std::string& path, const Image& image);

// scores[t][i]: the value of state i at step t. Each value v is drawn as a grey level
// (v - lo) / (hi - lo), clamped, white = hi; `cell_x` pixels per step, `cell_y` per state.
// Rows where a program's states begin are marked with a thin grey line on the left.
Image trellis_image(const std::vector<std::vector<double>>& scores, double lo, double hi, int cell_x = 3, int cell_y = 10,
                    const std::vector<std::size_t>& program_rows = {});

// The room's walls and boxes in grey and the observations as a polyline whose colour
// goes from blue (first) to red (last); `pixels_per_metre` sets the scale.
Image trajectory_image(const robot::World& world, const std::vector<Observation>& poses, double pixels_per_metre = 60);
// Several sequences (e.g. the training runs of one program), each its own polyline.
Image trajectory_image(const robot::World& world, const std::vector<std::vector<Observation>>& runs,
                       double pixels_per_metre = 60);

}  // namespace pbi::intention
