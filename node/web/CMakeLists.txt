# The web seat: HTTP and WebSocket (Boost.Beast), the seat's JSON and the page it serves
disnode_room(web PUBLIC disnode::live PRIVATE spdlog::spdlog PkgConfig::TURBOJPEG)
# Boost.Beast with the standard string_view
target_compile_definitions(disnode_web PRIVATE BOOST_BEAST_USE_STD_STRING_VIEW)
embed_text(disnode_web web_page/index.html kWebIndexHtml)
embed_text(disnode_web web_page/seat.js kWebSeatJs)
embed_text(disnode_web web_page/map.js kWebMapJs)
embed_text(disnode_web web_page/pilot.js kWebPilotJs)
embed_text(disnode_web web_page/style.css kWebStyleCss)
