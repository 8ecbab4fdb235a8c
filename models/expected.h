#pragma once
// Expected<T, E>: a value or the reason there is none. C++23's std::expected is not
// available with g++ 12 in C++20 mode, so this is the small subset Fovea uses.
// Expected<void, E> is for operations that give nothing but can fail (writing a file):
// `return {};` on success.

#include <cassert>
#include <utility>
#include <variant>

#include "models/diagnostic.h"

namespace fovea::models {

template <class E>
struct Unexpected {
    E error;
};
template <class E>
Unexpected<std::decay_t<E>> unexpected(E&& e) {
    return {std::forward<E>(e)};
}

template <class T, class E = Diagnostic>
class Expected {
  public:
    Expected(T value) : state_(std::in_place_index<0>, std::move(value)) {}
    template <class G>
    Expected(Unexpected<G> u) : state_(std::in_place_index<1>, std::move(u.error)) {}

    bool has_value() const { return state_.index() == 0; }
    explicit operator bool() const { return has_value(); }

    T& value() & {
        assert(has_value());
        return std::get<0>(state_);
    }
    const T& value() const& {
        assert(has_value());
        return std::get<0>(state_);
    }
    T&& value() && {
        assert(has_value());
        return std::get<0>(std::move(state_));
    }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const E& error() const& {
        assert(!has_value());
        return std::get<1>(state_);
    }
    E&& error() && {
        assert(!has_value());
        return std::get<1>(std::move(state_));
    }

  private:
    std::variant<T, E> state_;
};

template <class E>
class Expected<void, E> {
  public:
    Expected() = default;
    template <class G>
    Expected(Unexpected<G> u) : error_(std::move(u.error)), failed_(true) {}

    bool has_value() const { return !failed_; }
    explicit operator bool() const { return has_value(); }

    const E& error() const& {
        assert(!has_value());
        return error_;
    }
    E&& error() && {
        assert(!has_value());
        return std::move(error_);
    }

  private:
    E error_{};
    bool failed_ = false;
};

}  // namespace fovea::models
