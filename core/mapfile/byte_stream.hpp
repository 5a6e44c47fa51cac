#pragma once
// Little-endian binary writing and bounds-checked reading: every read states what it reads, and a
// read past the end throws blindnav::Error naming it instead of touching memory it does not own.

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/error.hpp"

namespace blindnav::mapfile {

static_assert(std::endian::native == std::endian::little, "map files are little-endian; add byte swapping");

class ByteWriter {
  public:
    template <typename T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
        bytes_.insert(bytes_.end(), p, p + sizeof(T));
    }
    void put_bytes(const void* data, std::size_t n) {
        const auto* p = static_cast<const std::uint8_t*>(data);
        bytes_.insert(bytes_.end(), p, p + n);
    }
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  private:
    std::vector<std::uint8_t> bytes_;
};

class ByteReader {
  public:
    ByteReader(const std::uint8_t* data, std::size_t size, std::string origin)
        : data_(data), size_(size), origin_(std::move(origin)) {}

    template <typename T>
    T get(const char* what) {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T), what);
        T v;
        std::memcpy(&v, data_ + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    double finite(const char* what);
    // A count of items each at least `item_bytes` long: refused when the rest of the file cannot hold them.
    std::uint64_t count(const char* what, std::size_t item_bytes, std::uint64_t limit);
    void get_bytes(void* out, std::size_t n, const char* what) {
        need(n, what);
        std::memcpy(out, data_ + pos_, n);
        pos_ += n;
    }
    // The next n bytes in place (no copy), after a bounds check.
    const std::uint8_t* take(std::size_t n, const char* what) {
        need(n, what);
        const std::uint8_t* p = data_ + pos_;
        pos_ += n;
        return p;
    }
    std::size_t remaining() const { return size_ - pos_; }
    [[noreturn]] void fail(const std::string& what) const;

  private:
    void need(std::size_t n, const char* what) const {
        if (n > size_ - pos_)
            fail(std::string("truncated while reading ") + what);
    }
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
    std::string origin_;
};

}  // namespace blindnav::mapfile
