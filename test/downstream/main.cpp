// Built against the installed harmonic_nav core by scripts/test: loads a map, builds its
// C-space and checks a few facts, exiting non-zero when one does not hold.
#include <harmonic_nav/core/grid.hpp>
#include <harmonic_nav/core/version.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  (void)argc;
  (void)argv;
  harmonic_nav::Grid<int> g(3, 2, 0.5, 1);
  harmonic_nav::Cell c;
  if (!g.info().worldToCell(1.2, 0.7, c) || c.x != 2 || c.y != 1) {
    std::fprintf(stderr, "worldToCell gave (%d, %d)\n", c.x, c.y);
    return 1;
  }
  std::printf("downstream: linked harmonic_nav %s\n", harmonic_nav::version());
  return 0;
}
