// imc-e2e-imagecheck: pixel checks on the screenshots of the windowed end-to-end run.
//   imc-e2e-imagecheck differ|same A.png B.png TOP BOTTOM LIMIT [LEFT RIGHT]
//   imc-e2e-imagecheck varied A.png LIMIT
// Looks at the rows from TOP to BOTTOM (fractions of the height, 0 = top), and of
// them the columns from LEFT to RIGHT (fractions of the width; default all), and prints
// the share of pixels where some channel of A and B differs by more than 32. `differ`
// passes when that share is at least LIMIT, `same` when it is at most LIMIT. `varied`
// passes when at least LIMIT of A's pixels differ that much from its top-left pixel
// (the image is not one flat colour).
// Exit 0 pass, 1 fail, 2 bad use or unreadable image.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "render/image.h"

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "varied") {
    const auto loaded = imc::render::read_png(argv[2]);
    if (!loaded) {
      std::fprintf(stderr, "imc-e2e-imagecheck: %s\n", loaded.error().message().c_str());
      return 2;
    }
    const imc::render::Image& a = loaded.value();
    const double limit = std::atof(argv[3]);
    const auto* corner = a.at(0, 0);
    long over = 0;
    const long total = long(a.width) * a.height;
    for (int y = 0; y < a.height; ++y) {
      for (int x = 0; x < a.width; ++x) {
        const auto* p = a.at(x, y);
        bool off = false;
        for (int c = 0; c < 3; ++c) off = off || std::abs(int(p[c]) - int(corner[c])) > 32;
        over += off ? 1 : 0;
      }
    }
    const double share = total > 0 ? double(over) / double(total) : 0.0;
    const bool pass = share >= limit;
    std::printf("varied %dx%d: %.4f of the pixels differ from the corner (limit %g): %s\n", a.width,
                a.height, share, limit, pass ? "pass" : "FAIL");
    return pass ? 0 : 1;
  }
  if (argc != 7 && argc != 9) {
    std::fprintf(stderr,
                 "usage: imc-e2e-imagecheck differ|same A.png B.png TOP BOTTOM LIMIT [LEFT RIGHT] "
                 "| varied A.png LIMIT\n");
    return 2;
  }
  const std::string mode = argv[1];
  if (mode != "differ" && mode != "same") {
    std::fprintf(stderr, "imc-e2e-imagecheck: mode must be differ or same, got '%s'\n",
                 mode.c_str());
    return 2;
  }
  const auto loaded_a = imc::render::read_png(argv[2]);
  const auto loaded_b = imc::render::read_png(argv[3]);
  if (!loaded_a || !loaded_b) {
    std::fprintf(stderr, "imc-e2e-imagecheck: %s\n",
                 (!loaded_a ? loaded_a.error() : loaded_b.error()).message().c_str());
    return 2;
  }
  const imc::render::Image& a = loaded_a.value();
  const imc::render::Image& b = loaded_b.value();
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "imc-e2e-imagecheck: sizes differ: %dx%d and %dx%d\n", a.width, a.height,
                 b.width, b.height);
    return 1;
  }
  const double top = std::atof(argv[4]), bottom = std::atof(argv[5]), limit = std::atof(argv[6]);
  const int y0 = static_cast<int>(top * a.height), y1 = static_cast<int>(bottom * a.height);
  if (!(0 <= y0 && y0 < y1 && y1 <= a.height)) {
    std::fprintf(stderr, "imc-e2e-imagecheck: rows %g..%g are not a range of the image\n", top,
                 bottom);
    return 2;
  }
  const double left = argc == 9 ? std::atof(argv[7]) : 0.0,
               right = argc == 9 ? std::atof(argv[8]) : 1.0;
  const int x0 = static_cast<int>(left * a.width), x1 = static_cast<int>(right * a.width);
  if (!(0 <= x0 && x0 < x1 && x1 <= a.width)) {
    std::fprintf(stderr, "imc-e2e-imagecheck: columns %g..%g are not a range of the image\n", left,
                 right);
    return 2;
  }
  long over = 0, total = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const auto* p = a.at(x, y);
      const auto* q = b.at(x, y);
      bool off = false;
      for (int c = 0; c < 3; ++c) off = off || std::abs(int(p[c]) - int(q[c])) > 32;
      over += off ? 1 : 0;
      ++total;
    }
  }
  const double share = double(over) / double(total);
  const bool pass = mode == "differ" ? share >= limit : share <= limit;
  std::printf("%s rows %.2f..%.2f, columns %.2f..%.2f: %.4f of %ld pixels differ (limit %g): %s\n",
              mode.c_str(), top, bottom, left, right, share, total, limit, pass ? "pass" : "FAIL");
  return pass ? 0 : 1;
}
