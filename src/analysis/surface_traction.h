// Surface tractions on an intruder from the contact forces on it, and the
// force balances the stress analysis of paper Sec. 3.2 and Sec. 4 must obey.
//
// What. The Airy fit (paper Eq. (chi) and Table 1) needs sigma_{rho rho} and
// sigma_{rho vartheta} on the intruder surface rho = rho0. They are taken
// from the contact forces on the intruder, not from the bulk coarse-grained
// field: each contact force f_c acting at the surface point s_c is spread
// along the arc with a normalised one-dimensional kernel psi,
//     t(s) = sum_c f_c psi(s - s_c),   int psi ds = 1 on the circle,
// the boundary interaction term of Weinhart, Thornton, Luding & Bokhove
// (2012, "From discrete particles to continuum fields near a boundary") as
// MercuryCG treats a wall. t is the force per unit length that the material
// exerts on the body, so the surface stress (compression positive, e_rho
// pointing into the upper intruder) is
//     sigma_{rho rho} = t . e_rho,   sigma_{rho vartheta} = t . e_vartheta,
// and oint t ds = sum_c f_c: the tractions balance the contact force on the
// body by construction, per frame and on average.
//
// Why not the bulk field. A coarse-graining kernel centred near the surface
// straddles the empty interior of the intruder, and the bond segments end at
// the contact points: a ring 0.5 d outside the surface carries only the
// share of each contact force's divergence that its kernel puts inside the
// ring (0.58 of the force for w = 2 d; `kernel_mass_inside_circle`). The
// bulk field stays for sigma_{vartheta vartheta}, which no traction
// carries; there it is divided by the material fraction of the kernel at
// the sampling point (`material_fraction`).
//
// Discretisation. The traction is evaluated at nodes uniform in the
// bipolar angle, vartheta_k = -pi + (k + 1/2) 2 pi / K, on the circle of
// radius R = D/2; the arc element there is ds_k = J(rho0, vartheta_k) 2 pi/K
// (R dphi = J dvartheta on the circle, J of paper Eq. (J)). The kernel is
// the one-dimensional Gaussian exp(-s^2/w^2)/(sqrt(pi) w) in the arc length
// s = R (phi - phi_c) (phi the polar angle about the centre, wrapped to
// (-pi, pi]), the marginal of the bulk kernel exp(-r^2/w^2)/(pi w^2). Each
// contact's kernel is normalised on the nodes themselves, sum_k psi ds_k = 1,
// so the node sum of t ds equals the contact sum to rounding for any K;
// without that normalisation it would be 1 only to the quadrature error
// (exponentially small once ds_k << w). The map stretches the surface at the
// top (ds there is 3 times ds at the gap for Delta = 2D), so the nodes are
// refined until ds <= w/3 everywhere (traction_refinement); Fourier
// coefficients in vartheta are the exact DFT of the fine node values.
//
// What the kernel does to the profile. Spreading the Cartesian components
// keeps the net force exactly, but a traction that turns with the normal is
// shortened: the angular mode m (in phi) of the components is multiplied by
// the kernel's transform exp(-m^2 w^2 / (4 R^2)). A uniform pressure comes
// out as p exp(-w^2/(4 R^2)): 0.990 p for w = 1 d, 0.961 p for w = 2 d at
// R = 5 d. No positive kernel keeps both the force (mode 0) and the
// pressure (mode 1); the default w = 1 d (about the spacing of the contacts)
// keeps the modes the order-8 fit uses to within 4% up to m = 2.
//
// Mirror. The lower intruder is mapped onto the upper one by y -> -y about
// the x axis: a contact at (x, y) relative to the lower centre with force
// (fx, fy) becomes one at (x, -y) relative to the upper centre with force
// (fx, -fy). The bipolar angle is unchanged, so the mirrored tractions are
// fitted with the same matrix C as the upper ones.
//
// Units: lengths d, forces k_n d, tractions and 2D stresses k_n.
#pragma once

#include <vector>

#include "analysis/airy_fit.h"
#include "analysis/airy_fourier.h"
#include "analysis/bipolar.h"

namespace granudrag::analysis {

/// A contact force on a circular body.
struct SurfaceContact {
  double x = 0.0, y = 0.0;    ///< contact point relative to the body's centre, d
  double fx = 0.0, fy = 0.0;  ///< force on the body, k_n d
};

/// A force in the plane, k_n d.
struct PlaneForce {
  double x = 0.0, y = 0.0;
};

/// The contacts of the lower intruder mirrored (y -> -y) onto the upper one.
std::vector<SurfaceContact> mirror_to_upper(const std::vector<SurfaceContact>& lower);

/// Sum of the contact forces.
PlaneForce contact_force_sum(const std::vector<SurfaceContact>& contacts);

/// K nodes on the upper surface rho = rho0, uniform in vartheta.
struct SurfaceNodes {
  std::vector<double> theta;     ///< vartheta_k = -pi + (k + 1/2) 2 pi / K
  std::vector<double> phi;       ///< polar angle of the node about the upper centre, (-pi, pi]
  std::vector<double> ds;        ///< arc element J(rho0, vartheta_k) 2 pi / K, d
  std::vector<double> erx, ery;  ///< e_rho (into the intruder)
  std::vector<double> etx, ety;  ///< e_vartheta
  double radius = 0.0;           ///< D/2, d
  double theta0() const;         ///< vartheta_0, the DFT's first angle
  std::size_t size() const { return theta.size(); }
};

/// The nodes of the upper surface of geo (K >= 17).
SurfaceNodes surface_nodes(const Bipolar& geo, int K);

/// Refinement M (odd) of K nodes for a traction of arc width w: the
/// smallest odd M with every arc element of the K M nodes at most w/3, so
/// that the kernel is resolved where the map stretches the surface most
/// (the top, J = a/(cosh rho0 - 1)). The K nodes are the fine nodes
/// (M - 1)/2 + M k, k = 0..K-1 (odd M keeps them a subset).
int traction_refinement(const Bipolar& geo, int K, double width);

/// Every M-th value, starting at (M - 1)/2: fine-node values at the K nodes.
std::vector<double> coarse_samples(const std::vector<double>& fine, int M);

/// Traction at the nodes, k_n (force per unit length on the body).
struct SurfaceTraction {
  std::vector<double> tx, ty;
};

/// t(s_k) = sum_c f_c psi(s_k - s_c) with the node-normalised arc kernel of
/// width w (d, > 0). Contact points are projected radially onto the circle.
/// Throws std::invalid_argument for w <= 0 or a contact at the centre.
SurfaceTraction surface_traction(const SurfaceNodes& nodes,
                                 const std::vector<SurfaceContact>& contacts, double width);

/// The same kernel without the node normalisation: the analytic
/// exp(-s^2/w^2)/(sqrt(pi) w) wrapped on the circle. Its node sum of
/// psi ds is 1 only to the quadrature error (a check of the nodes).
SurfaceTraction surface_traction_unnormalised(const SurfaceNodes& nodes,
                                              const std::vector<SurfaceContact>& contacts,
                                              double width);

/// Sum over the nodes of t ds: the net force on the body from the traction.
PlaneForce traction_force(const SurfaceNodes& nodes, const SurfaceTraction& t);

/// Surface stresses from a traction: rr = t . e_rho, rt = t . e_vartheta.
struct SurfaceStress {
  std::vector<double> rr, rt;
};
SurfaceStress surface_stress(const SurfaceNodes& nodes, const SurfaceTraction& t);

/// Net force on the body of a surface stress given by its Fourier series in
/// vartheta, oint (sigma_rr e_rho + sigma_rt e_vartheta) ds, evaluated on the
/// nodes (trapezoidal, exponentially accurate for the smooth periodic
/// integrand).
PlaneForce fourier_surface_force(const SurfaceNodes& nodes, const FourierSeries& rr,
                                 const FourierSeries& rt);

/// Surface stresses at the nodes, as fed to the Airy fit: sigma_rho_rho and
/// sigma_rho_vartheta (from tractions), sigma_vartheta_vartheta (from the
/// material side).
struct SurfaceFitInput {
  std::vector<double> rr, rt, tt;
};

/// Their order-8 series (exact DFT of the uniform nodes), Sigma_surf and X.
struct SurfaceAiryFit {
  FourierSeries rr, rt, tt;
  AirySurfaceVector Sigma;
  AiryFitResult fit;
};

/// The fit C X = Sigma_surf of paper Sec. 3.2 from node values.
SurfaceAiryFit airy_fit_surface(const AiryFitMatrix& C, const SurfaceNodes& nodes,
                                const SurfaceFitInput& in, const AiryFitOptions& opt = {});

/// The same fit from the three series themselves.
SurfaceAiryFit airy_fit_series(const AiryFitMatrix& C, const FourierSeries& rr,
                               const FourierSeries& rt, const FourierSeries& tt,
                               const AiryFitOptions& opt = {});

/// Net force on the upper intruder of the Airy field of paper Eq. (chi), from
/// its multivalued terms (every other term is single valued and carries
/// none): the jump of grad chi around the surface. The E and G terms give
///   F_x = 2 pi tanh(rho0/2) (E + G) = 2 pi sqrt((Delta - D)/(Delta + D)) (E + G),
/// the F term (x2, F vartheta sin vartheta) gives F_y = -2 pi F. So the
/// force-consistent E (G = 0) is E = F_x / (2 pi tanh(rho0/2)).
PlaneForce airy_net_force(const Bipolar& geo, const AiryCoefficients& X);
double airy_net_force_x(const Bipolar& geo, double E, double G);

/// -oint sigma . n ds of stresses sampled on a ring around the upper (or
/// lower) intruder at the points of surface_ring_points(geo, theta, offset,
/// upper) (n the outward normal; sigma compression positive, so this is the
/// force the material outside the ring exerts on what is inside). The ring
/// points lie on the rays through the surface points (rho0, vartheta_k), so
/// ds = r (2 J(rho0, vartheta) / D) dvartheta with r the ring radius; theta
/// uniform or not (periodic trapezoid in vartheta).
PlaneForce ring_traction_force(const Bipolar& geo, const std::vector<double>& theta,
                               const std::vector<CartesianPoint>& points,
                               const std::vector<CartesianStress>& stress, bool upper);

/// Fraction of the bulk kernel exp(-r^2/w^2)/(pi w^2), centred at distance s
/// from the centre of a circle of radius R, that lies inside the circle
/// (Rician integral, Simpson's rule with 4000 intervals).
double kernel_mass_inside_circle(double s, double R, double w);

/// Material fraction of that kernel at a point at distance s from an
/// intruder of radius R: 1 - kernel_mass_inside_circle(s, R, w). A
/// coarse-grained stress sampled there is attenuated by about this factor.
double material_fraction(double s, double R, double w);

/// Amplitude lambda of a model against a measurement, least squares
/// (model x lambda ~ measured): sum m s / sum m^2 over the entries where
/// mask != 0. NaN when the model vanishes there.
double model_amplitude(const std::vector<double>& model, const std::vector<double>& measured,
                       const std::vector<int>& mask);

}  // namespace granudrag::analysis
