// layering fixture: one forbidden include
#include <boost/asio.hpp>
