#pragma once
// Reading a protocol option's text from a device URI, with errors that name the device, the key and
// the value.

#include "imud/drivers/device_uri.hpp"

#include <initializer_list>
#include <string>
#include <string_view>

namespace imud::drivers {

/// A finite number > 0.
double positive_number(const DeviceUri& uri, const std::string& key, const std::string& text);
/// A whole number 1…max.
unsigned small_integer(const DeviceUri& uri, const std::string& key, const std::string& text, unsigned max);
/// The index of `text` in `choices`.
std::size_t one_of(const DeviceUri& uri, const std::string& key, const std::string& text,
                   std::initializer_list<std::string_view> choices);

}  // namespace imud::drivers
