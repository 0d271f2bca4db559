// Asymmetric-limit reference durations from Ruckig (Community version), for trajsim's tests.
// Random problems between arbitrary states, as in ../shared/data (limits over a decade each,
// positions within +-2, 15% of the axes starting outside a limit by up to 1.5x, targets
// resampled until Ruckig accepts them but for 2% of the axes), with
// asymmetric minima: vmin = -vmax * r_v, amin = -amax * r_a, r_v and r_a log-uniform in
// [0.25, 4]. Columns per axis d: p0_d v0_d a0_d pf_d vf_d af_d vmax_d vmin_d amax_d amin_d
// jmax_d after an id column, then result (0 solved, -100 refused as invalid) and duration [s] (-1 refused).
//   gen_asym AXES COUNT SEED
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <ruckig/ruckig.hpp>

template <size_t D>
int run(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto logu = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  std::printf("id,");
  for (size_t d = 0; d < D; ++d) {
    std::printf("%sp0_%zu,v0_%zu,a0_%zu,pf_%zu,vf_%zu,af_%zu,vmax_%zu,vmin_%zu,amax_%zu,amin_%zu,jmax_%zu",
                d ? "," : "", d, d, d, d, d, d, d, d, d, d, d);
  }
  std::printf(",result,duration\n");
  for (int k = 0; k < count; ++k) {
    ruckig::InputParameter<D> in;
    in.min_velocity = std::array<double, D>{};
    in.min_acceleration = std::array<double, D>{};
    for (size_t d = 0; d < D; ++d) {
      const double vmax = logu(0.3, 3), amax = logu(0.5, 5), jmax = logu(1, 10);
      const double vmin = -vmax * logu(0.25, 4), amin = -amax * logu(0.25, 4);
      auto in_v = [&] { return vmin + (vmax - vmin) * u(rng); };
      auto in_a = [&] { return amin + (amax - amin) * u(rng); };
      double v0 = in_v(), a0 = in_a();
      if (u(rng) < 0.15) {  // a start beyond a limit, up to 1.5x
        const double f = 1 + 0.5 * u(rng);
        switch (static_cast<int>(4 * u(rng))) {
          case 0: v0 = vmax * f; break;
          case 1: v0 = vmin * f; break;
          case 2: a0 = amax * f; break;
          default: a0 = amin * f; break;
        }
      }
      in.current_position[d] = 4 * u(rng) - 2;
      in.current_velocity[d] = v0;
      in.current_acceleration[d] = a0;
      in.target_position[d] = 4 * u(rng) - 2;
      // targets Ruckig accepts (the velocity before the target acceleration within the limits),
      // but for 2% of the axes, which keep the first draw
      const bool any_target = u(rng) < 0.02;
      double vf = in_v(), af = in_a();
      auto v_before = [&] { return vf - af * std::abs(af) / (2 * jmax); };
      while (!any_target && (v_before() > vmax || v_before() < vmin)) {
        vf = in_v();
        af = in_a();
      }
      in.target_velocity[d] = vf;
      in.target_acceleration[d] = af;
      in.max_velocity[d] = vmax;
      in.min_velocity.value()[d] = vmin;
      in.max_acceleration[d] = amax;
      in.min_acceleration.value()[d] = amin;
      in.max_jerk[d] = jmax;
    }
    ruckig::Ruckig<D, ruckig::StandardVector, false> otg;
    ruckig::Trajectory<D> traj;
    const auto res = otg.calculate(in, traj);
    std::printf("%d,", k);
    for (size_t d = 0; d < D; ++d) {
      std::printf("%s%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", d ? "," : "",
                  in.current_position[d], in.current_velocity[d], in.current_acceleration[d], in.target_position[d],
                  in.target_velocity[d], in.target_acceleration[d], in.max_velocity[d], in.min_velocity.value()[d],
                  in.max_acceleration[d], in.min_acceleration.value()[d], in.max_jerk[d]);
    }
    const bool ok = res == ruckig::Result::Working || res == ruckig::Result::Finished;
    std::printf(",%d,%.17g\n", ok ? 0 : static_cast<int>(res), ok ? traj.get_duration() : -1.0);
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: gen_asym AXES COUNT SEED\n");
    return 2;
  }
  const int axes = std::atoi(argv[1]), count = std::atoi(argv[2]);
  const unsigned seed = static_cast<unsigned>(std::atoi(argv[3]));
  return axes == 1 ? run<1>(count, seed) : axes == 6 ? run<6>(count, seed) : 2;
}
