// One side of the cross-vendor test, built once per DDS vendor
// (pbi-test-interop-peer-fastdds, pbi-test-interop-peer-cyclonedds):
//   send     makes a writer per topic type, prints "matched" once each has a reader, waits
//            for "go" on stdin, writes two samples of every type with every field set,
//            disposes one program, prints "sent"
//   receive  makes a reader per topic type, prints "ready" once each has matched a writer,
//            then "ok <topic>" per topic whose samples arrived equal to what `send` wrote,
//            "mismatch <topic> <json>" for any other; exits 0 when all topics are ok and
//            the dispose was seen carrying the program's name
// The handshake matters: a volatile reader only gets what is written after it has
// matched the writer itself, and the two sides match at different moments.
#include <condition_variable>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <pbi_idl/pbi_reflect.hpp>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"

using namespace pbi;
using namespace std::chrono_literals;

namespace {

constexpr bus::Topic<msg::LatencyProbe> kProbe{"pbi/bench/interop", bus::Intent::kEvent};

// Every topic of the system plus the keyless benchmark type.
template <class F>
void for_each_interop_topic(F&& f)
{
    bus::for_each_topic(f);
    f(kProbe);
}

uint32_t seed_of(const std::string& topic)
{
    uint32_t h = 7;
    for (char c : topic) {
        h = h * 31 + static_cast<unsigned char>(c);
    }
    return h % 1000;
}

int send(bus::Participant& p)
{
    std::vector<std::function<bool()>> write_all;
    std::vector<std::function<bool()>> acknowledged;
    bool ok = true;
    for_each_interop_topic([&]<class T>(const bus::Topic<T>& topic) {
        auto w = std::make_shared<bus::Publisher<T>>(p.publisher(topic));
        if (!w->wait_for_matched(1, 30s)) {
            std::cerr << "send: no reader for " << topic.name << '\n';
            ok = false;
        }
        const uint32_t seed = seed_of(topic.name);
        const bool reliable = bus::qos_for(topic.intent).reliable;
        write_all.push_back([w, seed, reliable] {
            bool written = true;
            // Best effort may drop a sample on the way; repeats make delivery certain enough.
            for (int repeat = 0; repeat < (reliable ? 1 : 10); ++repeat) {
                for (uint32_t s : {seed, seed + 1000}) {
                    written = w->write(msg::make_example<T>(s)).ok() && written;
                }
                if (!reliable) {
                    std::this_thread::sleep_for(20ms);
                }
            }
            if constexpr (std::is_same_v<T, msg::Program>) {
                written = w->dispose(msg::make_example<T>(seed)).ok() && written;
            }
            return written;
        });
        acknowledged.push_back([w, reliable] { return !reliable || w->wait_for_acknowledgments(20s); });
    });
    std::cout << (ok ? "matched" : "not matched") << std::endl;
    std::string go;
    std::getline(std::cin, go);
    for (auto& write : write_all) {
        ok = write() && ok;
    }
    for (auto& acked : acknowledged) {
        ok = acked() && ok;
    }
    std::cout << (ok ? "sent" : "send failed") << std::endl;
    return ok ? 0 : 1;
}

int receive(bus::Participant& p)
{
    std::mutex m;
    std::condition_variable cv;
    std::map<std::string, std::set<uint32_t>> seen;  // topic -> seeds received intact
    std::set<std::string> ok_topics;
    bool disposed = false;
    int topics = 0;
    std::vector<std::shared_ptr<void>> readers;
    std::vector<std::function<bool()>> matched;
    for_each_interop_topic([&]<class T>(const bus::Topic<T>& topic) {
        ++topics;
        const std::string name = topic.name;
        const uint32_t seed = seed_of(name);
        auto r = std::make_shared<bus::Subscriber<T>>(
            p.subscriber(topic, [&, name, seed](const T& sample, const bus::SampleInfo& info) {
                std::lock_guard lock(m);
                if (!info.valid_data) {
                    if constexpr (std::is_same_v<T, msg::Program>) {
                        // The disposal names its instance: the written program's key, nothing else.
                        msg::Program key;
                        key.name(msg::make_example<T>(seed).name());
                        if (sample == key) {
                            disposed = true;
                        } else {
                            std::cout << "mismatch disposal " << msg::to_json(sample).dump() << std::endl;
                        }
                    }
                    cv.notify_all();
                    return;
                }
                bool equal = false;
                for (uint32_t s : {seed, seed + 1000}) {
                    if (sample == msg::make_example<T>(s)) {
                        seen[name].insert(s);
                        equal = true;
                    }
                }
                if (!equal) {
                    std::cout << "mismatch " << name << ' ' << msg::to_json(sample).dump() << std::endl;
                } else if (seen[name].size() == 2 && ok_topics.insert(name).second) {
                    std::cout << "ok " << name << std::endl;
                }
                cv.notify_all();
            }));
        readers.push_back(r);
        matched.push_back([r] { return r->wait_for_matched(1, 30s); });
    });
    bool all_matched = true;
    for (auto& m1 : matched) {
        all_matched = m1() && all_matched;
    }
    std::cout << (all_matched ? "ready" : "not matched") << std::endl;
    std::unique_lock lock(m);
    const bool all = cv.wait_for(lock, 60s, [&] { return static_cast<int>(ok_topics.size()) == topics && disposed; });
    if (!all) {
        std::cout << "incomplete: " << ok_topics.size() << " of " << topics << " topics"
                  << (disposed ? "" : ", no dispose seen") << std::endl;
    }
    return all ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    const std::string mode = argc > 1 ? argv[1] : "";
    bus::Participant p(bus::BusConfig::from_env(std::string("interop-") + bus::Participant::vendor()));
    if (mode == "send") return send(p);
    if (mode == "receive") return receive(p);
    std::cerr << "usage: pbi-test-interop-peer-<vendor> send|receive\n";
    return 2;
}
