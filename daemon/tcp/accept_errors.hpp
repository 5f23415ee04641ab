#pragma once
// An accept that failed for want of descriptors or memory (EMFILE, ENFILE, ENOBUFS, ENOMEM): the
// TCP server and the web server then accept again only after kAcceptRetry, since accepting again
// at once would fail again at once.

#include <boost/asio/error.hpp>
#include <boost/system/error_code.hpp>

#include <chrono>

namespace imud::daemon {

inline constexpr auto kAcceptRetry = std::chrono::milliseconds(100);

inline bool out_of_descriptors(const boost::system::error_code& ec) {
  return ec == boost::system::errc::too_many_files_open || ec == boost::system::errc::too_many_files_open_in_system ||
         ec == boost::asio::error::no_buffer_space || ec == boost::system::errc::not_enough_memory;
}

}  // namespace imud::daemon
