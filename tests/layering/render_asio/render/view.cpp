// layering fixture: one forbidden include
#include <boost/asio/ip/tcp.hpp>
