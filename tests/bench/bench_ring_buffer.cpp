// ns per push/pop of the frame ring buffer, alone and across two threads.
#include <thread>

#include <benchmark/benchmark.h>

#include "core/common/frame.hpp"
#include "core/common/ring_buffer.hpp"

namespace {

void BM_PushPopSameThread(benchmark::State& state) {
    blindnav::RingBuffer<blindnav::Frame> rb(64, blindnav::Overflow::drop_oldest);
    blindnav::Frame f;
    f.grey = cv::Mat(8, 8, CV_8UC1);
    for (auto _ : state) {
        rb.push(f);
        benchmark::DoNotOptimize(rb.pop());
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PushPopSameThread);

void BM_TwoThreads(benchmark::State& state) {
    constexpr int kBatch = 10000;
    for (auto _ : state) {
        blindnav::RingBuffer<std::uint64_t> rb(1024, blindnav::Overflow::reject);
        std::thread consumer([&] {
            int got = 0;
            while (got < kBatch) {
                if (rb.pop())
                    ++got;
            }
        });
        for (std::uint64_t i = 0; i < kBatch;) {
            if (rb.push(i))
                ++i;
        }
        consumer.join();
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_TwoThreads)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
