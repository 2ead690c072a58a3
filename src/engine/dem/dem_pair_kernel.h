// DemPairKernel: the spring-dashpot force law of engine/dem/dem_contact_model.h for four touching pairs or wall
// contacts at once (AVX2), over structure-of-arrays batches the DEM engine's owner pass fills.
//
// The scalar law branches on every contact (a fresh contact's weighting, the spring's rotation, the
// Coulomb cap, rolling resistance), and each branch the CPU guesses wrong throws away the overlap of one
// contact's long chain of divisions and square roots with the next one's. Here every lane computes both
// sides of each branch and keeps one, so four contacts' chains run side by side. It performs the same IEEE
// operations in the same order as contact_force (Eigen sums a 3-vector's products as x0 + (x1 + x2); no
// fused multiply-add: the kernel is compiled for AVX2 without FMA), so the results are bit for bit the
// scalar law's, which test_dem checks by running a scene both ways.
//
// Where the CPU has no AVX2, or the scene sets engine.dem.kernel = "scalar", the engine runs the scalar law
// contact by contact (DemEngine::Impl::pair_row and wall_row).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace millsim {
namespace dem_detail {

/// Fields of a batch of touching pairs (SI units as named; i is the owner, j the partner).
enum PairField : int {
  // Geometry: d = x_i - x_j (m), |d|^2 (m^2), r_i + r_j, r_i, r_j (m).
  kDx, kDy, kDz, kD2, kCut, kRi, kRj,
  // Half-step velocities: v_i - v_j (m/s), spins of i and of j (rad/s).
  kVhX, kVhY, kVhZ, kWhiX, kWhiY, kWhiZ, kWhjX, kWhjY, kWhjZ,
  // Predicted end-of-step velocities: the same three.
  kVpX, kVpY, kVpZ, kWpiX, kWpiY, kWpiZ, kWpjX, kWpjY, kWpjZ,
  // Tangential spring (m), in; advanced, out.
  kSx, kSy, kSz,
  // Normal damping c_n (N s/m); 1 for a contact not touching at the previous evaluation, else 0.
  kCn, kFresh,
  // The contact's law: k_n, k_t (N/m; Hertz-Mindlin: N/m^1.5), c_t / c_n (1), friction (1), rolling lever (m);
  // I_i I_j / (I_i + I_j) where the lever is > 0, else 0 (kg m^2).
  kKn, kKt, kCtCn, kMu, kRoll, kIeff,
  // Out: force on i (N), torque on i (N m), torque on j (N m), overlap (m).
  kFx, kFy, kFz, kTix, kTiy, kTiz, kTjx, kTjy, kTjz, kOverlap,
  kPairFieldCount
};

/// Fields of a batch of touching wall contacts (particle i against a wall).
enum WallField : int {
  // Unit normal from the wall towards the centre (1), overlap (m).
  kWNx, kWNy, kWNz, kWOverlap,
  // Contact-point velocity of i relative to the wall, half-step and predicted (m/s); predicted omega_i minus
  // the drum's (rad/s).
  kWVhX, kWVhY, kWVhZ, kWVpX, kWVpY, kWVpZ, kWWpX, kWWpY, kWWpZ,
  // Tangential spring (m), in; advanced, out.
  kWSx, kWSy, kWSz,
  // As for pairs: c_n, fresh, the law, and I_i (kg m^2).
  kWCn, kWFresh, kWKn, kWKt, kWCtCn, kWMu, kWRoll, kWIeff,
  // Out: force on i (N), its tangential part (N), rolling torque on i (N m), normal force (N).
  kWFx, kWFy, kWFz, kWTx, kWTy, kWTz, kWRx, kWRy, kWRz, kWFn,
  kWallFieldCount
};

/// The inputs and outputs of a batch of contacts, one array of doubles per field (fields 0 .. fields - 1 of
/// PairField or WallField). Lanes past the batch's count up to a multiple of kLanes hold copies of its last
/// contact, whose results are not read.
class ContactBatch {
 public:
  static constexpr int kLanes = 4;
  explicit ContactBatch(int fields) : fields_(fields) {}
  /// Room for at least `contacts` contacts (rounded up to lanes); keeps nothing.
  void reserve(int contacts);
  int capacity() const { return cap_; }
  double* operator[](int f) { return data_ + std::size_t(f) * std::size_t(stride_); }
  const double* operator[](int f) const { return data_ + std::size_t(f) * std::size_t(stride_); }
  /// Copies contact `from` into the lanes [from + 1, to) (the padding of a batch).
  void pad(int from, int to);

 private:
  int fields_ = 0;
  std::vector<double> buf_;
  double* data_ = nullptr;  // buf_'s first 32-byte boundary
  int cap_ = 0;
  int stride_ = 0;  // doubles from one field to the next (>= cap_)
};

/// Whether pair_kernel and wall_kernel can run here (the CPU has AVX2).
bool pair_kernel_available();

/// Evaluates pairs [0, n) of b (PairField; n a multiple of kLanes): forces, torques, overlaps and advanced
/// springs, as pair_row and contact_force<false> give them. dt: time step (s); spring_dt: time the springs
/// advance (dt, or 0 on an initial evaluation; s); hertz: the Hertz-Mindlin law (kKn, kKt and kCn are then
/// scaled by sqrt(delta), sqrt(delta) and delta^(1/4) as contact_force scales them). Only where
/// pair_kernel_available().
void pair_kernel(ContactBatch& b, int n, double dt, double spring_dt, bool hertz);
/// The same for wall contacts (WallField): forces, their parts and advanced springs, as contact_force<false>.
void wall_kernel(ContactBatch& b, int n, double dt, double spring_dt, bool hertz);

}  // namespace dem_detail
}  // namespace millsim
