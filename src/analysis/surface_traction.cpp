#include "analysis/surface_traction.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace granudrag::analysis {

namespace {

constexpr double kPi = std::numbers::pi;

// Angle wrapped to (-pi, pi].
double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// Kernel values exp(-s^2/w^2) of one contact at every node, wrapped over
// the neighbouring images of the circle; returns their node sum of psi ds
// with psi = value / (sqrt(pi) w).
template <class Store>
void spread_contact(const SurfaceNodes& nodes, const SurfaceContact& c, double width,
                    bool normalise, Store store) {
  if (!(width > 0.0))
    throw std::invalid_argument("surface_traction: the arc kernel width must be > 0");
  const double r = std::hypot(c.x, c.y);
  if (!(r > 0.0))
    throw std::invalid_argument("surface_traction: a contact point at the body's centre");
  const double phi_c = std::atan2(c.y, c.x);
  const double R = nodes.radius, circumference = 2.0 * kPi * R;
  const double inv_w2 = 1.0 / (width * width), norm = 1.0 / (std::sqrt(kPi) * width);
  const std::size_t K = nodes.size();
  thread_local std::vector<double> psi;
  psi.assign(K, 0.0);
  double sum = 0.0;
  for (std::size_t k = 0; k < K; ++k) {
    const double s = R * wrap_angle(nodes.phi[k] - phi_c);
    double v = 0.0;
    for (int m = -2; m <= 2; ++m) {
      const double sm = s + m * circumference;
      v += std::exp(-sm * sm * inv_w2);
    }
    psi[k] = v * norm;
    sum += psi[k] * nodes.ds[k];
  }
  const double scale = normalise ? 1.0 / sum : 1.0;
  for (std::size_t k = 0; k < K; ++k) store(k, psi[k] * scale);
}

SurfaceTraction traction(const SurfaceNodes& nodes, const std::vector<SurfaceContact>& contacts,
                         double width, bool normalise) {
  SurfaceTraction t;
  t.tx.assign(nodes.size(), 0.0);
  t.ty.assign(nodes.size(), 0.0);
  for (const SurfaceContact& c : contacts)
    spread_contact(nodes, c, width, normalise, [&](std::size_t k, double psi) {
      t.tx[k] += c.fx * psi;
      t.ty[k] += c.fy * psi;
    });
  return t;
}

}  // namespace

std::vector<SurfaceContact> mirror_to_upper(const std::vector<SurfaceContact>& lower) {
  std::vector<SurfaceContact> out(lower.size());
  for (std::size_t i = 0; i < lower.size(); ++i)
    out[i] = {lower[i].x, -lower[i].y, lower[i].fx, -lower[i].fy};
  return out;
}

PlaneForce contact_force_sum(const std::vector<SurfaceContact>& contacts) {
  PlaneForce f;
  for (const SurfaceContact& c : contacts) {
    f.x += c.fx;
    f.y += c.fy;
  }
  return f;
}

double SurfaceNodes::theta0() const {
  return theta.empty() ? 0.0 : theta.front();
}

SurfaceNodes surface_nodes(const Bipolar& geo, int K) {
  if (K < 17)
    throw std::invalid_argument("surface_nodes: K must be at least 17 (order-8 Fourier series)");
  SurfaceNodes n;
  n.radius = 0.5 * geo.D();
  const double rho0 = geo.rho0(), h = 2.0 * kPi / K;
  const CartesianPoint c = geo.centre(true);
  for (int k = 0; k < K; ++k) {
    const double th = -kPi + (k + 0.5) * h;
    const CartesianPoint p = geo.surface_point(th, true);
    const auto g = Bipolar::gamma(rho0, th);
    n.theta.push_back(th);
    n.phi.push_back(std::atan2(p.y - c.y, p.x - c.x));
    n.ds.push_back(geo.J(rho0, th) * h);
    n.erx.push_back(g[0]);
    n.ery.push_back(g[1]);
    n.etx.push_back(-g[1]);
    n.ety.push_back(g[0]);
  }
  return n;
}

int traction_refinement(const Bipolar& geo, int K, double width) {
  if (!(width > 0.0) || K < 1)
    throw std::invalid_argument("traction_refinement: needs K >= 1 and width > 0");
  const double ds_max = geo.J(geo.rho0(), 0.0) * 2.0 * kPi / K;  // at the top, vartheta = 0
  int M = 1;
  while (ds_max / M > width / 3.0) M += 2;
  return M;
}

std::vector<double> coarse_samples(const std::vector<double>& fine, int M) {
  if (M < 1 || M % 2 == 0 || fine.size() % static_cast<std::size_t>(M) != 0)
    throw std::invalid_argument("coarse_samples: M must be odd and divide the node count");
  std::vector<double> out;
  for (std::size_t j = static_cast<std::size_t>(M - 1) / 2; j < fine.size();
       j += static_cast<std::size_t>(M))
    out.push_back(fine[j]);
  return out;
}

SurfaceTraction surface_traction(const SurfaceNodes& nodes,
                                 const std::vector<SurfaceContact>& contacts, double width) {
  return traction(nodes, contacts, width, true);
}

SurfaceTraction surface_traction_unnormalised(const SurfaceNodes& nodes,
                                              const std::vector<SurfaceContact>& contacts,
                                              double width) {
  return traction(nodes, contacts, width, false);
}

PlaneForce traction_force(const SurfaceNodes& nodes, const SurfaceTraction& t) {
  PlaneForce f;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    f.x += t.tx[k] * nodes.ds[k];
    f.y += t.ty[k] * nodes.ds[k];
  }
  return f;
}

SurfaceStress surface_stress(const SurfaceNodes& nodes, const SurfaceTraction& t) {
  SurfaceStress s;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    s.rr.push_back(t.tx[k] * nodes.erx[k] + t.ty[k] * nodes.ery[k]);
    s.rt.push_back(t.tx[k] * nodes.etx[k] + t.ty[k] * nodes.ety[k]);
  }
  return s;
}

PlaneForce fourier_surface_force(const SurfaceNodes& nodes, const FourierSeries& rr,
                                 const FourierSeries& rt) {
  PlaneForce f;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const double srr = rr(nodes.theta[k]), srt = rt(nodes.theta[k]);
    f.x += (srr * nodes.erx[k] + srt * nodes.etx[k]) * nodes.ds[k];
    f.y += (srr * nodes.ery[k] + srt * nodes.ety[k]) * nodes.ds[k];
  }
  return f;
}

SurfaceAiryFit airy_fit_surface(const AiryFitMatrix& C, const SurfaceNodes& nodes,
                                const SurfaceFitInput& in, const AiryFitOptions& opt) {
  if (in.rr.size() != nodes.size() || in.rt.size() != nodes.size() || in.tt.size() != nodes.size())
    throw std::invalid_argument(
        "airy_fit_surface: the surface stresses are not given at every node");
  const double t0 = nodes.theta0();
  return airy_fit_series(C, fourier_dft_uniform(in.rr, kAiryOrder, t0),
                         fourier_dft_uniform(in.rt, kAiryOrder, t0),
                         fourier_dft_uniform(in.tt, kAiryOrder, t0), opt);
}

SurfaceAiryFit airy_fit_series(const AiryFitMatrix& C, const FourierSeries& rr,
                               const FourierSeries& rt, const FourierSeries& tt,
                               const AiryFitOptions& opt) {
  SurfaceAiryFit f;
  f.rr = rr;
  f.rt = rt;
  f.tt = tt;
  f.Sigma = airy_surface_vector(rr, rt, tt);
  f.fit = airy_fit_solve(C, f.Sigma, opt);
  return f;
}

double airy_net_force_x(const Bipolar& geo, double E, double G) {
  return 2.0 * kPi * std::tanh(0.5 * geo.rho0()) * (E + G);
}

PlaneForce ring_traction_force(const Bipolar& geo, const std::vector<double>& theta,
                               const std::vector<CartesianPoint>& points,
                               const std::vector<CartesianStress>& stress, bool upper) {
  const std::size_t K = theta.size();
  if (points.size() != K || stress.size() != K || K < 3)
    throw std::invalid_argument(
        "ring_traction_force: theta, points and stresses differ in length (or < 3)");
  const CartesianPoint c = geo.centre(upper);
  const double rho = upper ? geo.rho0() : -geo.rho0();
  PlaneForce F;
  for (std::size_t k = 0; k < K; ++k) {
    double tp = theta[(k + 1) % K], tm = theta[(k + K - 1) % K];
    if (k + 1 == K) tp += 2.0 * kPi;
    if (k == 0) tm -= 2.0 * kPi;
    const double nx0 = points[k].x - c.x, ny0 = points[k].y - c.y;
    const double r = std::hypot(nx0, ny0);
    const double nx = nx0 / r, ny = ny0 / r;
    const double ds = r * 2.0 * geo.J(rho, theta[k]) / geo.D() * 0.5 * (tp - tm);
    F.x -= (stress[k].xx * nx + stress[k].xy * ny) * ds;
    F.y -= (stress[k].xy * nx + stress[k].yy * ny) * ds;
  }
  return F;
}

PlaneForce airy_net_force(const Bipolar& geo, const AiryCoefficients& X) {
  return {airy_net_force_x(geo, X[airy_index::E], X[airy_index::G]), -2.0 * kPi * X[airy_index::F]};
}

double kernel_mass_inside_circle(double s, double R, double w) {
  if (!(w > 0.0) || !(R >= 0.0) || !(s >= 0.0))
    throw std::invalid_argument("kernel_mass_inside_circle: needs w > 0, R >= 0, s >= 0");
  // Radial density of the isotropic Gaussian of variance sig2 per axis
  // centred at distance s: (r/sig2) exp(-(r^2 + s^2)/(2 sig2)) I0(r s/sig2),
  // written with the scaled Bessel function I0(z) e^-z so that large z
  // does not overflow.
  const double sig2 = 0.5 * w * w;
  const int n = 4000;
  const double h = R / n;
  auto f = [&](double r) {
    const double z = r * s / sig2;
    const double i0e = std::cyl_bessel_i(0.0, z) * std::exp(-z);
    return r / sig2 * std::exp(-(r - s) * (r - s) / (2.0 * sig2)) * i0e;
  };
  if (R == 0.0) return 0.0;
  double sum = f(0.0) + f(R);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * f(k * h);
  return sum * h / 3.0;
}

double material_fraction(double s, double R, double w) {
  return 1.0 - kernel_mass_inside_circle(s, R, w);
}

double model_amplitude(const std::vector<double>& model, const std::vector<double>& measured,
                       const std::vector<int>& mask) {
  if (model.size() != measured.size() || model.size() != mask.size())
    throw std::invalid_argument("model_amplitude: model, measurement and mask differ in length");
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < model.size(); ++k)
    if (mask[k] && std::isfinite(model[k]) && std::isfinite(measured[k])) {
      num += model[k] * measured[k];
      den += model[k] * model[k];
    }
  return den > 0.0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace granudrag::analysis
