#include <embevo/embevo.hpp>
