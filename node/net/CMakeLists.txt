# The wire: multicast UDP sockets (Boost.Asio), pcap files, the stop signal
disnode_room(net PUBLIC disnode::config disnode::dynamics Boost::system PRIVATE PkgConfig::PCAP)
