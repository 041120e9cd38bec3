// The force-chain figure of the ci profile obeys what statics and the contact
// law force on it: the pair at rest (panel 0, the stress_fields run below
// F_Y) is held by its contacts alone -- intruders feel no bottom friction, so
// the contact forces on the two intruders sum to -2 F_drag along x -- and no
// contact exceeds the Coulomb bound |f_t| <= mu f_n, which sliding contacts
// reach. The data is the figure's own table (out/figchain.csv), so a figure
// that drew a wrong or partial network fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GRANUDRAG_CI_PROFILE_DIR) / "out";

// Columns by name ("fn [k_n d]" -> "fn"), rows after the '#' lines.
struct Csv {
  std::map<std::string, std::vector<double>> col;
  std::size_t rows = 0;
};

Csv read_table(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> names;
  Csv t;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    if (names.empty()) {
      while (std::getline(ss, cell, ',')) names.push_back(cell.substr(0, cell.find(" [")));
      continue;
    }
    for (std::size_t c = 0; std::getline(ss, cell, ','); ++c)
      t.col[names.at(c)].push_back(std::stod(cell));
    ++t.rows;
  }
  return t;
}

}  // namespace

TEST(ForceChains, ThePairAtRestIsHeldByItsContactsAndNoContactExceedsCoulomb) {
  const Csv t = read_table(kOut / "figchain.csv");
  ASSERT_GT(t.rows, 1000u);
  const double mu = 0.2;  // contact.mu of the ci profile (paper.yaml)
  double fx_on_pair = 0.0, f_drag = 0.0;
  std::size_t on_intruders = 0, sliding = 0;
  for (std::size_t r = 0; r < t.rows; ++r) {
    const double fn = t.col.at("fn")[r], ft = t.col.at("ft")[r];
    ASSERT_GT(fn, 0.0) << "row " << r;
    EXPECT_LE(std::abs(ft), mu * fn * (1 + 1e-9)) << "row " << r;
    if (t.col.at("sliding")[r] == 1.0) {
      ++sliding;
      EXPECT_NEAR(std::abs(ft), mu * fn, 1e-9 * fn) << "row " << r;
    }
    if (t.col.at("panel")[r] != 0.0) continue;
    f_drag = t.col.at("F_drag")[r];
    // A contact with an intruder runs from its surface (a) to the disk's
    // centre (b); n points from the disk to the intruder.
    if (t.col.at("i")[r] < 3999.5) continue;  // 4000 disks: ids 4000, 4001 are the intruders
    const double dx = t.col.at("x_a")[r] - t.col.at("x_b")[r];
    const double dy = t.col.at("y_a")[r] - t.col.at("y_b")[r];
    const double len = std::hypot(dx, dy);
    const double nx = dx / len, ny = dy / len;
    fx_on_pair += fn * nx - ft * ny;  // t = (-n_y, n_x)
    ++on_intruders;
  }
  EXPECT_GT(sliding, 0u);
  ASSERT_GT(on_intruders, 4u);
  ASSERT_GT(f_drag, 0.0);
  // At rest to 0.01 d in 500 t0: the pair's acceleration is nil, so the
  // contacts balance the two drag forces.
  EXPECT_NEAR(fx_on_pair, -2.0 * f_drag, 0.01 * f_drag);
}
