#pragma once
// Where a node's datagrams go and come from: the settings of node/net/transport.hpp
// (config/transport_settings.hpp, which the exercise file and the command line fill), apart from
// its sockets so that the command line and the tools' option structs need no Boost.Asio.

#include "config/transport_settings.hpp"
#include "dynamics/error.hpp"

namespace disnode::node {

using config::TransportMode;
using config::TransportSettings;

// Bad settings or a socket that cannot be set up; what() is a sentence for the user.
class TransportError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace disnode::node
