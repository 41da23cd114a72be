// Hand-written explicit Runge-Kutta steppers: rk4 (fixed step), dopri5 and dop853 (adaptive,
// with the methods' own continuous extensions).
//
// Why hand-written when ARKODE has the same tables: ARKODE's ERKStep offers the Dormand-Prince
// 5(4) tableau but only a generic Hermite interpolant, not the methods' own 4th-order (DOPRI5)
// and 7th-order (DOP853) continuous extensions, and no DOP853 at all. bench/bench_integrators.cpp
// measures the cost against ARKODE with the same tableau; docs/integrators.md has the figures.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kosmodyn/sim/steppers/factories.hpp"
#include "kosmodyn/sim/steppers/rk_base.hpp"
#include "kosmodyn/sim/steppers/stepper_common.hpp"

namespace kosmodyn::sim::detail {
namespace {

/// Butcher tableau of an explicit method whose last stage is the derivative at the new point
/// (first same as last): c[S-1] = 1 and a[S-1][*] = b.
template <int S>
struct FsalTableau {
  std::array<double, S> c;
  std::array<std::array<double, S>, S> a;
};

// Dormand & Prince (1980), as in Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., Table 5.2
// (II.5) and Hairer's dopri5.f.
constexpr FsalTableau<7> kDopri5{
    {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0},
    {{{},
      {1.0 / 5.0},
      {3.0 / 40.0, 9.0 / 40.0},
      {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
      {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
      {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
      {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}}}};
// Error coefficients b - b_hat (dopri5.f, E1..E7).
constexpr std::array<double, 7> kDopri5E{71.0 / 57600.0,   0.0,          -71.0 / 16695.0,
                                         71.0 / 1920.0,    -17253.0 / 339200.0, 22.0 / 525.0,
                                         -1.0 / 40.0};
// Dense output coefficients of the 4th-order continuous extension (dopri5.f, D1..D7;
// Hairer, Norsett & Wanner, Solving ODEs I, II.6, "Dense output for DOPRI5").
constexpr std::array<double, 7> kDopri5D{-12715105075.0 / 11282082432.0, 0.0,
                                         87487479700.0 / 32700410799.0,
                                         -10690763975.0 / 1880347072.0,
                                         701980252875.0 / 199316789632.0,
                                         -1453857185.0 / 822651844.0,
                                         69997945.0 / 29380423.0};

// DOP853 (Dormand & Prince 8(5,3)), coefficients of Hairer's dop853.f (Hairer, Norsett &
// Wanner, Solving ODEs I, II.10): 12 stages + the FSAL stage 13 (row 12 = b).
constexpr FsalTableau<13> kDop853{
    {0.0, 0.526001519587677318785587544488e-01, 0.789002279381515978178381316732e-01,
     0.118350341907227396726757197510, 0.281649658092772603273242802490,
     0.333333333333333333333333333333, 0.25, 0.307692307692307692307692307692,
     0.651282051282051282051282051282, 0.6, 0.857142857142857142857142857142, 1.0, 1.0},
    {{{},
      {5.26001519587677318785587544488e-2},
      {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
      {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2},
      {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
       9.24834003261792003115737966543e-1},
      {3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
       1.25467687566822425016691814123e-1},
      {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1,
       6.02165389804559606850219397283e-2, -1.7578125e-2},
      {3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1,
       1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
       8.27378916381402288758473766002e-3},
      {6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825,
       -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
       2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
      {4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468,
       -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
       1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
       -2.03312017085086261358222928593e-2},
      {-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209,
       1.09143734899672957818500254654, -8.14978701074692612513997267357,
       -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
       2.49360555267965238987089396762, -3.0467644718982195003823669022},
      {2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1,
       -2.00087205822486249909675718444, -1.79589318631187989172765950534e1,
       2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
       -8.87285693353062954433549289258, 1.23605671757943030647266201528e1,
       6.43392746015763530355970484046e-1},
      {5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0, 4.45031289275240888144113950566,
       1.89151789931450038304281599044, -5.8012039600105847814672114227,
       3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
       2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2}}}};
// b - bhh (3rd-order embedded error estimate), dop853.f: bhh1, bhh2, bhh3 at stages 1, 9, 12.
constexpr std::array<double, 12> kDop853E3{
    5.42937341165687622380535766363e-2 - 0.244094488188976377952755905512, 0.0, 0.0, 0.0, 0.0,
    4.45031289275240888144113950566, 1.89151789931450038304281599044,
    -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1 - 0.733846688281611857341361741547,
    -1.52160949662516078556178806805e-1, 2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2 - 0.220588235294117647058823529412e-1};
// 5th-order error estimate coefficients er1..er12 (dop853.f).
constexpr std::array<double, 12> kDop853E5{
    0.1312004499419488073250102996e-1, 0.0, 0.0, 0.0, 0.0, -0.1225156446376204440720569753e1,
    -0.4957589496572501915214079952, 0.1664377182454986536961530415e1,
    -0.3503288487499736816886487290, 0.3341791187130174790297318841,
    0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1};
// Three extra stages of the 7th-order dense output (dop853.f, c14..c16, a141..a1615).
constexpr std::array<double, 3> kDop853CExtra{0.1, 0.2, 0.777777777777777777777777777778};
constexpr std::array<std::array<double, 16>, 3> kDop853AExtra{{
    {5.61675022830479523392909219681e-2, 0.0, 0.0, 0.0, 0.0, 0.0,
     2.53500210216624811088794765333e-1, -2.46239037470802489917441475441e-1,
     -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1,
     8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3, -8.298e-3},
    {3.18346481635021405060768473261e-2, 0.0, 0.0, 0.0, 0.0,
     2.83009096723667755288322961402e-2, 5.35419883074385676223797384372e-2,
     -5.49237485713909884646569340306e-2, 0.0, 0.0, -1.08347328697249322858509316994e-4,
     3.82571090835658412954920192323e-4, -3.40465008687404560802977114492e-4,
     1.41312443674632500278074618366e-1},
    {-4.28896301583791923408573538692e-1, 0.0, 0.0, 0.0, 0.0, -4.69762141536116384314449447206,
     7.68342119606259904184240953878, 4.06898981839711007970213554331,
     3.56727187455281109270669543021e-1, 0.0, 0.0, 0.0, -1.39902416515901462129418009734e-3,
     2.9475147891527723389556272149, -9.15095847217987001081870187138},
}};
// Dense output coefficients d41..d716 (dop853.f), rows for the 4th..7th interpolant terms.
constexpr std::array<std::array<double, 16>, 4> kDop853D{{
    {-0.84289382761090128651353491142e1, 0.0, 0.0, 0.0, 0.0, 0.56671495351937776962531783590,
     -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1,
     0.21170345824450282767155149946e1, -0.87139158377797299206789907490,
     0.22404374302607882758541771650e1, 0.63157877876946881815570249290,
     -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2,
     -0.91946323924783554000451984436e1, -0.44360363875948939664310572000e1},
    {0.10427508642579134603413151009e2, 0.0, 0.0, 0.0, 0.0, 0.24228349177525818288430175319e3,
     0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3,
     -0.22113666853125306036270938578e2, 0.77334326684722638389603898808e1,
     -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1,
     0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2,
     -0.93529243588444783865713862664e1, 0.35816841486394083752465898540e2},
    {0.19985053242002433820987653617e2, 0.0, 0.0, 0.0, 0.0, -0.38703730874935176555105901742e3,
     -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3,
     -0.11573902539959630126141871134e2, 0.68812326946963000169666922661e1,
     -0.10006050966910838403183860980e1, 0.77771377980534432092869265740,
     -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2,
     0.84320405506677161018159903784e2, 0.11992291136182789328035130030e2},
    {-0.25693933462703749003312586129e2, 0.0, 0.0, 0.0, 0.0, -0.15418974869023643374053993627e3,
     -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3,
     0.93405324183624310003907691704e2, -0.37458323136451633156875139351e2,
     0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2,
     -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2,
     -0.39177261675615439165231486172e2, -0.14972683625798562581422125276e3},
}};

/// Classical 4th-order Runge-Kutta at a fixed step; dense output by the cubic Hermite
/// interpolant through (x, f) at both ends (3rd order, C1).
class Rk4Stepper final : public ExplicitRkBase {
 public:
  explicit Rk4Stepper(const IntegratorOptions& o)
      : ExplicitRkBase(o, 5, false, ControllerConstants{}, "rk4") {
    lazy_end_derivative_ = true;
  }

 protected:
  RhsStatus attempt(double h, double t_new) override {
    ensure_end_derivative();  // the previous step's end, unless a restart computed it
    const double t = t_;
    tmp_ = x_ + (0.5 * h) * f_;
    if (eval(t + 0.5 * h, tmp_, k_[1]) == RhsStatus::Retry) return RhsStatus::Retry;
    tmp_ = x_ + (0.5 * h) * k_[1];
    if (eval(t + 0.5 * h, tmp_, k_[2]) == RhsStatus::Retry) return RhsStatus::Retry;
    tmp_ = x_ + h * k_[2];
    if (eval(t_new, tmp_, k_[3]) == RhsStatus::Retry) return RhsStatus::Retry;
    x_new_ = x_ + (h / 6.0) * (f_ + 2.0 * (k_[1] + k_[2]) + k_[3]);
    if (skip_end_) return RhsStatus::Ok;
    return eval(t_new, x_new_, k_[4]);
  }
  double error_norm(double /*h*/) override { return 0.0; }
  void prepare_dense(double /*h*/) const override {}
  void evaluate_dense(double s, double h, Vector& out) const override {
    ensure_end_derivative();
    cubic_hermite(s, h, x_prev_, f_prev_, x_, f_, out);
  }
  Vector& f_new() override { return k_[4]; }
};

/// Dormand-Prince 5(4), FSAL, 4th-order dense output, PI step control (Hairer's dopri5.f).
class Dopri5Stepper final : public ExplicitRkBase {
 public:
  explicit Dopri5Stepper(const IntegratorOptions& o)
      : ExplicitRkBase(o, 7, o.adaptive,
                       // dopri5.f defaults: beta = 0.04, expo1 = 1/5 - 0.75 beta, fac1 = 0.2, fac2 = 10
                       ControllerConstants{0.2 - 0.04 * 0.75, 0.04, 0.2, 10.0, 0.9, 5}, "dopri5") {}

 protected:
  RhsStatus attempt(double h, double t_new) override {
    for (int s = 1; s < 7; ++s) {
      Vector& target = (s == 6) ? x_new_ : tmp_;
      target = x_;
      for (int j = 0; j < s; ++j) {
        const double a = kDopri5.a[s][j];
        if (a != 0.0) target.noalias() += (h * a) * K(static_cast<std::size_t>(j));
      }
      const double ts = (s == 6) ? t_new : t_ + kDopri5.c[s] * h;
      if (eval(ts, target, k_[s]) == RhsStatus::Retry) return RhsStatus::Retry;
    }
    return RhsStatus::Ok;
  }
  double error_norm(double h) override {
    err_.setZero();
    for (std::size_t j = 0; j < 7; ++j) {
      if (kDopri5E[j] != 0.0) err_.noalias() += (h * kDopri5E[j]) * K(j);
    }
    double sum = 0.0;
    for (Eigen::Index i = 0; i < err_.size(); ++i) {
      const double r = err_[i] / weight(i);
      sum += r * r;
    }
    return std::sqrt(sum / static_cast<double>(err_.size()));
  }
  void prepare_dense(double h) const override {
    // rcont1..rcont5 of dopri5.f: K0 = f_prev_ (start), K6 = f_ (end), middle stages in k_.
    ydiff_ = x_ - x_prev_;
    bspl_ = h * f_prev_ - ydiff_;
    r4_ = ydiff_ - h * f_ - bspl_;
    r5_ = (h * kDopri5D[0]) * f_prev_ + (h * kDopri5D[6]) * f_;
    for (int j = 2; j <= 5; ++j) r5_.noalias() += (h * kDopri5D[j]) * k_[j];
  }
  void evaluate_dense(double s, double /*h*/, Vector& out) const override {
    const double s1 = 1.0 - s;
    out = x_prev_ + s * (ydiff_ + s1 * (bspl_ + s * (r4_ + s1 * r5_)));
  }
  Vector& f_new() override { return k_[6]; }
  void allocate_method(Eigen::Index n) override {
    for (Vector* v : {&ydiff_, &bspl_, &r4_, &r5_}) v->setZero(n);
  }

 private:
  mutable Vector ydiff_, bspl_, r4_, r5_;
};

/// Dormand-Prince 8(5,3) with its 7th-order dense output (Hairer's dop853.f).
class Dop853Stepper final : public ExplicitRkBase {
 public:
  explicit Dop853Stepper(const IntegratorOptions& o)
      : ExplicitRkBase(o, 13, o.adaptive,
                       // dop853.f defaults: beta = 0, expo1 = 1/8, fac1 = 0.333, fac2 = 6
                       ControllerConstants{1.0 / 8.0, 0.0, 0.333, 6.0, 0.9, 8}, "dop853") {}

 protected:
  RhsStatus attempt(double h, double t_new) override {
    for (int s = 1; s < 13; ++s) {
      Vector& target = (s == 12) ? x_new_ : tmp_;
      target = x_;
      for (int j = 0; j < s; ++j) {
        const double a = kDop853.a[s][j];
        if (a != 0.0) target.noalias() += (h * a) * K(static_cast<std::size_t>(j));
      }
      const double ts = (s == 12) ? t_new : t_ + kDop853.c[s] * h;
      if (eval(ts, target, k_[s]) == RhsStatus::Retry) return RhsStatus::Retry;
    }
    return RhsStatus::Ok;
  }
  double error_norm(double h) override {
    // dop853.f: err = |h| * sum(err5^2) / sqrt(n * (sum(err5^2) + 0.01 sum(err3^2))).
    err_.setZero();
    err3_.setZero();
    for (std::size_t j = 0; j < 12; ++j) {
      if (kDop853E5[j] != 0.0) err_.noalias() += kDop853E5[j] * K(j);
      if (kDop853E3[j] != 0.0) err3_.noalias() += kDop853E3[j] * K(j);
    }
    double e5 = 0.0, e3 = 0.0;
    for (Eigen::Index i = 0; i < err_.size(); ++i) {
      const double w = weight(i);
      e5 += (err_[i] / w) * (err_[i] / w);
      e3 += (err3_[i] / w) * (err3_[i] / w);
    }
    double deno = e5 + 0.01 * e3;
    if (deno <= 0.0) deno = 1.0;
    const double err = std::abs(h) * e5 / std::sqrt(deno * static_cast<double>(err_.size()));
    err_ *= h;  // so that messages compare like with like
    return err;
  }
  void prepare_dense(double h) const override {
    // Extra stages 14..16 (indices 13..15) from x_prev_ with the 13 accepted-step stages.
    auto Kd = [this](std::size_t j) -> const Vector& {
      if (j == 0) return f_prev_;
      if (j == 12) return f_;
      if (j < 12) return k_[j];
      return extra_[j - 13];
    };
    for (std::size_t s = 0; s < 3; ++s) {
      dtmp_ = x_prev_;
      for (std::size_t j = 0; j < 13 + s; ++j) {
        const double a = kDop853AExtra[s][j];
        if (a != 0.0) dtmp_.noalias() += (h * a) * Kd(j);
      }
      const double ts = t_prev_ + kDop853CExtra[s] * h;
      if (eval(ts, dtmp_, extra_[s]) == RhsStatus::Retry) {
        throw IntegrationError(ts, "the right-hand side refused a dense-output stage of dop853 (Retry)");
      }
      require_finite(*sys_, ts, extra_[s], "derivative (dense-output stage)");
    }
    // Interpolant terms (dop853.f, rcont1..rcont8).
    F_[0] = x_ - x_prev_;
    F_[1] = h * f_prev_ - F_[0];
    F_[2] = 2.0 * F_[0] - h * (f_ + f_prev_);
    for (std::size_t r = 0; r < 4; ++r) {
      F_[3 + r].setZero();
      for (std::size_t j = 0; j < 16; ++j) {
        const double d = kDop853D[r][j];
        if (d != 0.0) F_[3 + r].noalias() += (h * d) * Kd(j);
      }
    }
  }
  void evaluate_dense(double s, double /*h*/, Vector& out) const override {
    const double s1 = 1.0 - s;
    out = x_prev_ + s * (F_[0] + s1 * (F_[1] + s * (F_[2] + s1 * (F_[3] + s * (F_[4] + s1 * (F_[5] + s * F_[6]))))));
  }
  Vector& f_new() override { return k_[12]; }
  void allocate_method(Eigen::Index n) override {
    err3_.setZero(n);
    dtmp_.setZero(n);
    for (Vector& v : extra_) v.setZero(n);
    for (Vector& v : F_) v.setZero(n);
  }

 private:
  Vector err3_;
  mutable Vector dtmp_;
  mutable std::array<Vector, 3> extra_;
  mutable std::array<Vector, 7> F_;
};

}  // namespace

std::unique_ptr<Stepper> make_rk4_stepper(const IntegratorOptions& o) { return std::make_unique<Rk4Stepper>(o); }
std::unique_ptr<Stepper> make_dopri5_stepper(const IntegratorOptions& o) { return std::make_unique<Dopri5Stepper>(o); }
std::unique_ptr<Stepper> make_dop853_stepper(const IntegratorOptions& o) { return std::make_unique<Dop853Stepper>(o); }

}  // namespace kosmodyn::sim::detail
