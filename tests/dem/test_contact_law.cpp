// The linear spring-dashpot law with Coulomb friction (paper Eqs. 2-3,
// Luding 2008 eq. 20) evaluated by hand.
#include <gtest/gtest.h>

#include "dem/contact_law.h"

namespace granudrag::dem {
namespace {

TEST(ContactLaw, NormalForceIsSpringPlusDashpot) {
  const LinearSpringDashpot law;  // k_n = 1, eta_n = 1
  double xi = 0.0;
  const ContactForce f = law.evaluate({0.01, -0.1, 0.0, 0.0, 0.0}, xi);
  EXPECT_DOUBLE_EQ(f.fn, 0.01 + 0.1);  // k delta - eta v_n, v_n < 0 approaching
  EXPECT_EQ(f.ft, 0.0);
}

TEST(ContactLaw, StickBelowTheCoulombCap) {
  const LinearSpringDashpot law;
  double xi = 0.0;
  const ContactForce f = law.evaluate({0.01, -0.1, 0.01, 0.001, 0.0}, xi);
  EXPECT_FALSE(f.sliding);
  EXPECT_DOUBLE_EQ(xi, 0.001);
  EXPECT_DOUBLE_EQ(f.ft, -0.001 - 0.01);  // -k_t xi - eta_t v_t, |.| < 0.2 * 0.11
}

TEST(ContactLaw, SlipResetsTheSpringToTheCap) {
  const LinearSpringDashpot law;
  double xi = 0.0;
  const ContactForce f = law.evaluate({0.01, -0.1, 0.01, 0.05, 0.0}, xi);
  EXPECT_TRUE(f.sliding);
  EXPECT_DOUBLE_EQ(f.ft, -0.2 * 0.11);
  // After the reset the trial force of the spring equals the cap exactly.
  EXPECT_DOUBLE_EQ(-1.0 * xi - 1.0 * 0.01, f.ft);
  EXPECT_DOUBLE_EQ(xi, 0.022 - 0.01);
}

TEST(ContactLaw, AttractiveNormalForceAllowsNoFriction) {
  const LinearSpringDashpot law;
  double xi = 0.003;
  const ContactForce f = law.evaluate({0.001, 0.1, 0.02, 0.0, 0.0}, xi);
  EXPECT_DOUBLE_EQ(f.fn, 0.001 - 0.1);  // dashpot attraction near separation is kept
  EXPECT_EQ(f.ft, 0.0);
  EXPECT_TRUE(f.sliding);
  EXPECT_DOUBLE_EQ(xi, -0.02);  // -(0 + eta_t v_t)/k_t
}

}  // namespace
}  // namespace granudrag::dem
