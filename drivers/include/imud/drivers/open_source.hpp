#pragma once
// One place that turns a device URI into a Source, dispatching on the scheme.

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/source.hpp"

#include <memory>
#include <string>
#include <vector>

namespace imud::drivers {

/// Opens the device. Throws std::invalid_argument for an unknown scheme or bad parameters (the
/// message names the URI and lists what is known), std::runtime_error (or a subclass) when the
/// device cannot be opened.
std::unique_ptr<Source> open_source(const DeviceUri& uri);

/// The schemes open_source understands today, for help texts.
std::vector<std::string> supported_schemes();

}  // namespace imud::drivers
