// A stand-in for the lecture's original ppm.h (https://github.com/githole/edubpt): the
// colour type and the image writer that tools/original/driver.cpp replaces, under the
// same include guard (test_cli.cpp, tools/bench-original).
#ifndef _PPM_H_
#define _PPM_H_
#include <string>

namespace edubpt {

struct Color {
    double x, y, z;
};
inline void save_ppm_file(const std::string&, const Color*, int, int) {}

}  // namespace edubpt
#endif
