#include "core/common/ring_buffer.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace blindnav {
namespace {

TEST(RingBuffer, RejectsNonPowerOfTwoCapacity) {
    EXPECT_THROW(RingBuffer<int>(3, Overflow::reject), std::invalid_argument);
    EXPECT_THROW(RingBuffer<int>(1, Overflow::reject), std::invalid_argument);
    EXPECT_NO_THROW(RingBuffer<int>(8, Overflow::reject));
}

TEST(RingBuffer, FifoOrderAndEmpty) {
    RingBuffer<int> rb(4, Overflow::reject);
    EXPECT_FALSE(rb.pop().has_value());
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(rb.push(i));
    for (int i = 0; i < 4; ++i)
        EXPECT_EQ(rb.pop().value(), i);
    EXPECT_FALSE(rb.pop().has_value());
}

TEST(RingBuffer, RejectPolicyRefusesWhenFullAndCounts) {
    RingBuffer<int> rb(4, Overflow::reject);
    for (int i = 0; i < 4; ++i)
        ASSERT_TRUE(rb.push(i));
    EXPECT_FALSE(rb.push(99));
    EXPECT_EQ(rb.dropped(), 1u);
    EXPECT_EQ(rb.pop().value(), 0);  // the oldest survived
}

TEST(RingBuffer, DropOldestKeepsTheNewest) {
    RingBuffer<int> rb(4, Overflow::drop_oldest);
    for (int i = 0; i < 10; ++i)
        EXPECT_TRUE(rb.push(i));
    EXPECT_EQ(rb.dropped(), 6u);
    std::vector<int> got;
    while (auto v = rb.pop())
        got.push_back(*v);
    EXPECT_EQ(got, (std::vector<int>{6, 7, 8, 9}));
}

TEST(RingBuffer, PopNewestDiscardsOlderItems) {
    RingBuffer<int> rb(8, Overflow::reject);
    for (int i = 0; i < 5; ++i)
        rb.push(i);
    EXPECT_EQ(rb.pop_newest().value(), 4);
    EXPECT_EQ(rb.dropped(), 4u);
    EXPECT_FALSE(rb.pop_newest().has_value());
}

TEST(RingBuffer, WrapsAroundManyTimes) {
    RingBuffer<int> rb(2, Overflow::reject);
    for (int i = 0; i < 1000; ++i) {
        ASSERT_TRUE(rb.push(i));
        ASSERT_EQ(rb.pop().value(), i);
    }
}

// Two threads hammer the buffer; every item is either received once, in order, or counted as
// dropped. Runs clean under ThreadSanitizer (make tsan).
void stress(Overflow policy) {
    constexpr int kItems = 200000;
    RingBuffer<std::vector<int>> rb(16, policy);  // a non-trivial payload, as frames are
    std::atomic<bool> done{false};
    std::vector<int> received;
    received.reserve(kItems);
    std::thread consumer([&] {
        for (;;) {
            auto v = rb.pop();
            if (v) {
                received.push_back(v->at(0));
                ASSERT_EQ(v->size(), 3u);
                ASSERT_EQ((*v)[2], (*v)[0] * 2);
            } else if (done.load(std::memory_order_acquire)) {
                while (auto rest = rb.pop())
                    received.push_back(rest->at(0));
                break;
            }
        }
    });
    int refused = 0;
    for (int i = 0; i < kItems; ++i) {
        if (!rb.push(std::vector<int>{i, 1, 2 * i}))
            ++refused;
    }
    done.store(true, std::memory_order_release);
    consumer.join();
    for (std::size_t i = 1; i < received.size(); ++i) {
        ASSERT_LT(received[i - 1], received[i]) << "order broken or duplicate at " << i;
    }
    EXPECT_EQ(received.size() + rb.dropped(), static_cast<std::size_t>(kItems));
    if (policy == Overflow::drop_oldest) {
        ASSERT_FALSE(received.empty());
        // Whatever happened in between, the last item pushed is kept unless the consumer was
        // reading the slot at that instant (then the newest push itself is counted as refused).
        EXPECT_TRUE(received.back() == kItems - 1 || refused > 0);
    } else {
        EXPECT_EQ(static_cast<std::uint64_t>(refused), rb.dropped());
    }
}

TEST(RingBufferStress, RejectPolicyTwoThreads) {
    stress(Overflow::reject);
}
TEST(RingBufferStress, DropOldestTwoThreads) {
    stress(Overflow::drop_oldest);
}

}  // namespace
}  // namespace blindnav
