// Two translation units (this and headers_second_tu.cpp) include every public header and are linked together:
// a function defined in a header without `inline` fails to link here.
#include <embevo/embevo.hpp>

int main() { return 0; }
