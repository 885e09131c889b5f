# The wire: multicast UDP sockets (Boost.Asio), addresses, the tools' event loop (stop signals,
# listening), the UNIX clock, pcap files
disnode_room(net PUBLIC disnode::config disnode::dynamics Boost::system PRIVATE PkgConfig::PCAP)
