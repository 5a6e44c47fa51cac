#pragma once
// Bounded lock-free ring buffer between two pipeline stages (one producer thread, one consumer
// thread). Capacity is a power of two and all storage is allocated in the constructor.
//
// Two overflow policies:
//  - Overflow::reject: a push into a full buffer fails and the item is counted as dropped. For
//    streams where every item matters and the producer can decide what to do.
//  - Overflow::drop_oldest: a push into a full buffer discards the oldest item first, so the
//    consumer always finds the newest frames ("keep only the newest"): a slow stage sees fresh
//    data instead of building latency.
//
// Design: per-slot sequence numbers (as in D. Vyukov's bounded queue). Each slot's sequence tells
// whose turn it is, so a reader never sees a half-written item. In drop_oldest mode the producer
// acts as a second consumer to discard the oldest item; the pop position is therefore claimed with
// a compare-and-swap, which keeps producer and consumer from taking the same slot.

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

namespace blindnav {

enum class Overflow { reject, drop_oldest };

template <typename T>
class RingBuffer {
  public:
    RingBuffer(std::size_t capacity, Overflow policy)
        : mask_(capacity - 1), policy_(policy), slots_(std::make_unique<Slot[]>(capacity)) {
        if (capacity < 2 || !std::has_single_bit(capacity)) {
            throw std::invalid_argument("RingBuffer capacity must be a power of two >= 2");
        }
        for (std::size_t i = 0; i < capacity; ++i) {
            slots_[i].sequence.store(i, std::memory_order_relaxed);
        }
    }

    RingBuffer(const RingBuffer&) = delete;
    RingBuffer& operator=(const RingBuffer&) = delete;

    // Producer side. Returns false when the item was not stored (reject policy, full buffer, or a
    // drop_oldest buffer whose oldest slot the consumer is reading at this very moment).
    bool push(T item) {
        const std::uint64_t pos = push_pos_.load(std::memory_order_relaxed);
        Slot& slot = slots_[pos & mask_];
        if (slot.sequence.load(std::memory_order_acquire) != pos) {
            // Full. Either refuse, or free the oldest slot and try once more.
            if (policy_ == Overflow::reject || !discard_oldest() ||
                slot.sequence.load(std::memory_order_acquire) != pos) {
                dropped_.fetch_add(1, std::memory_order_relaxed);
                return false;
            }
        }
        slot.value = std::move(item);
        slot.sequence.store(pos + 1, std::memory_order_release);
        push_pos_.store(pos + 1, std::memory_order_relaxed);
        return true;
    }

    // Consumer side: the oldest item, or nothing when empty.
    std::optional<T> pop() {
        T out;
        if (!take(&out)) {
            return std::nullopt;
        }
        return out;
    }

    // Consumer side: the newest item, discarding (and counting) every older one.
    std::optional<T> pop_newest() {
        std::optional<T> newest;
        T out;
        while (take(&out)) {
            if (newest) {
                dropped_.fetch_add(1, std::memory_order_relaxed);
            }
            newest = std::move(out);
        }
        return newest;
    }

    std::size_t capacity() const { return mask_ + 1; }
    // Items discarded or refused so far (a pipeline statistic; approximate while running).
    std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
    // Approximate fill level, for statistics only.
    std::size_t size_approx() const {
        const std::uint64_t head = push_pos_.load(std::memory_order_relaxed);
        const std::uint64_t tail = pop_pos_.load(std::memory_order_relaxed);
        return head > tail ? static_cast<std::size_t>(head - tail) : 0;
    }

  private:
    struct Slot {
        std::atomic<std::uint64_t> sequence{0};
        T value{};
    };

    // Claims the oldest filled slot with a CAS (producer and consumer may race for it).
    bool take(T* out) {
        std::uint64_t pos = pop_pos_.load(std::memory_order_relaxed);
        for (;;) {
            Slot& slot = slots_[pos & mask_];
            const std::uint64_t seq = slot.sequence.load(std::memory_order_acquire);
            if (seq == pos + 1) {
                if (pop_pos_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
                    *out = std::move(slot.value);
                    slot.value = T{};  // release resources (e.g. image buffers) held by the slot
                    slot.sequence.store(pos + mask_ + 1, std::memory_order_release);
                    return true;
                }
                // pos was reloaded by the failed CAS; retry.
            } else if (seq < pos + 1) {
                return false;  // empty
            } else {
                pos = pop_pos_.load(std::memory_order_relaxed);  // another taker moved on
            }
        }
    }

    bool discard_oldest() {
        T victim;
        if (!take(&victim)) {
            return false;
        }
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return true;
    }

    // 64 bytes on every target we build for; std::hardware_destructive_interference_size warns in
    // headers on GCC because its value may differ between translation units.
    static constexpr std::size_t kCacheLine = 64;

    const std::uint64_t mask_;
    const Overflow policy_;
    std::unique_ptr<Slot[]> slots_;
    alignas(kCacheLine) std::atomic<std::uint64_t> push_pos_{0};
    alignas(kCacheLine) std::atomic<std::uint64_t> pop_pos_{0};
    alignas(kCacheLine) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace blindnav
