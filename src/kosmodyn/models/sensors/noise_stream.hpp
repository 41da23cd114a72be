#pragma once
// The random stream of one sensor (issue 13: "each sensor has its own stream").
//
// Choice: a counter-based generator, Philox4x32-10 (Salmon et al., "Parallel random numbers: as
// easy as 1, 2, 3", SC'11; the Random123 headers the Monte Carlo campaign already uses). A draw is
// a pure function of
//     key     = SplitMix64(campaign seed XOR a constant naming the sensors' domain),
//     counter = (stream = run index << 32 | sensor index,  sample index k,  draw slot j),
// so a sensor's noise at its sample k depends only on (seed, run, sensor, k, j): not on the
// thread count, not on the order the sensors are sampled in, not on how many other sensors there
// are, and not on how many numbers an earlier sample used. There is no generator state to carry in
// the sensor's State, to copy, or to corrupt when a sample is skipped or repeated.
//
// Why not a std::mt19937_64 per sensor, seeded from a hash of (seed, sensor): it would work for
// order independence too, but its 2.5 kB state would make every sensor State large, a draw would
// depend on how many draws came before (a term switched off in a Monte Carlo run would shift the
// realisations of all the others), and skipping to sample k costs k steps.
//
// Draw slots: each error term owns fixed slots j (output_chain.hpp: kDrawWhite, ...), so that
// switching one error term off, or dispersing its size, leaves the realisations of the others
// unchanged. Slot j uses Philox block j/2 and one half of its Box-Muller pair.
//
// Domain separation: the Monte Carlo dispersions use Philox with key = the campaign seed and
// counter = (run, draw) (sim/montecarlo.hpp). The sensors' key is a different function of the
// same seed, so the two families of numbers never coincide.
#include <cstdint>

namespace kosmodyn::models::sensors {

/// SplitMix64's output function (Steele, Lea & Flood, OOPSLA 2014): a bijection of 64-bit words
/// with good avalanche, used to turn a seed into a Philox key.
std::uint64_t splitmix64(std::uint64_t x);

/// Identifies one sensor's stream. Plain data: copied into the sensor's State at build.
struct NoiseStream {
  std::uint64_t key = 0;     ///< Philox key (from the campaign seed)
  std::uint64_t stream = 0;  ///< (run index << 32) | sensor index
};

/// The stream of sensor `sensor_index` in run `run_index` of a campaign with `campaign_seed`
/// (a single run: run_index 0).
NoiseStream sensor_noise_stream(std::uint64_t campaign_seed, std::uint32_t run_index, std::uint32_t sensor_index);

/// Two independent standard normal numbers of block `block` at sample `sample_index`
/// (Box-Muller on the two 53-bit uniforms of one Philox output). sample_index < 2^48,
/// block < 2^16.
void standard_normal_pair(const NoiseStream& s, std::uint64_t sample_index, std::uint32_t block, double& n0, double& n1);

/// Standard normal number of draw slot `slot` at sample `sample_index` (block slot/2, half slot%2).
double standard_normal(const NoiseStream& s, std::uint64_t sample_index, std::uint32_t slot);

/// Uniform number in (0, 1) of draw slot `slot` at sample `sample_index` (its own blocks: the
/// uniform and the normal of one slot are different numbers).
double uniform01(const NoiseStream& s, std::uint64_t sample_index, std::uint32_t slot);

}  // namespace kosmodyn::models::sensors
