// find_peaks, peak_prominences and peak_widths against SciPy's definitions on
// signals small enough to work out by hand; each expectation carries its
// derivation.
#include <gtest/gtest.h>

#include <limits>

#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/signal/peaks.hpp"

namespace test_peaks {

using jam::signal::Bound;
using jam::signal::find_peaks;
using jam::signal::Peak;
using jam::signal::peak_prominences;
using jam::signal::peak_widths;
using jam::signal::PeakOptions;

std::vector<std::size_t> indices(const std::vector<Peak>& peaks) {
  std::vector<std::size_t> out;
  for (const Peak& p : peaks) out.push_back(p.index);
  return out;
}

using Idx = std::vector<std::size_t>;

// Index:                         0  1  2  3  4  5  6  7  8
const std::vector<double> k_hills{0, 2, 1, 4, 1, 3, 0, 5, 0};
// Peaks 1 (2), 3 (4), 5 (3), 7 (5). Prominence without a window:
//  p1: left min x0 = 0; right min x2 = 1 before x3 = 4 > 2; 2 - max(0, 1) = 1, bases (0, 2)
//  p3: left min 0 at 0; right min 0 at 6 before x7 = 5 > 4;  4 - 0 = 4,        bases (0, 6)
//  p5: left min 1 at 4 before x3 = 4 > 3; right min 0 at 6;  3 - max(1, 0) = 2, bases (4, 6)
//  p7: left reaches the start, first minimum 0 met at 6 (x0 = 0 is not smaller);
//      right min 0 at 8; 5 - 0 = 5, bases (6, 8)

TEST(LocalMaxima, PlateausGiveTheirMiddleRoundedDown) {
  // Index:                   0  1  2  3  4  5  6  7  8  9  10 11 12
  const std::vector<double> x{0, 1, 1, 0, 2, 2, 2, 2, 1, 3, 3, 3, 0};
  // Plateaus [1,2] -> 1 (size 2), [4,7] -> (4+7)/2 = 5 (size 4), [9,11] -> 10 (size 3).
  const auto peaks = find_peaks(x);
  ASSERT_EQ(indices(peaks), (Idx{1, 5, 10}));
  EXPECT_EQ(peaks[0].plateau_size, 2u);
  EXPECT_EQ(peaks[1].plateau_size, 4u);
  EXPECT_EQ(peaks[1].left_edge, 4u);
  EXPECT_EQ(peaks[1].right_edge, 7u);
  EXPECT_EQ(peaks[2].plateau_size, 3u);
  EXPECT_DOUBLE_EQ(peaks[1].height, 2.0);
}

TEST(LocalMaxima, EndsAndShouldersAreNotPeaks) {
  // A plateau that touches either end is not known to fall on that side.
  EXPECT_TRUE(find_peaks({0, 1, 2, 2}).empty());
  EXPECT_TRUE(find_peaks({2, 2, 1, 0}).empty());
  EXPECT_TRUE(find_peaks({3, 1, 0, 1, 3}).empty());
  EXPECT_TRUE(find_peaks({1, 2}).empty());
  EXPECT_TRUE(find_peaks({}).empty());
  // A shoulder [1,2] that rises further to x3 = 2 is no peak; only 3 is.
  EXPECT_EQ(indices(find_peaks({0, 1, 1, 2, 0})), (Idx{3}));
}

TEST(FindPeaks, PlateauSizeFilter) {
  const std::vector<double> x{0, 1, 1, 0, 2, 2, 2, 2, 1, 3, 3, 3, 0};  // sizes 2, 4, 3
  PeakOptions opt;
  opt.plateau_size = Bound::at_least(3);
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{5, 10}));
  opt.plateau_size = Bound::between(2, 3);  // inclusive at both ends
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1, 10}));
}

TEST(FindPeaks, HeightFilterIsInclusive) {
  const std::vector<double> x{0, 3, 1, 5, 2, 4, 0};  // peaks 1 (3), 3 (5), 5 (4)
  PeakOptions opt;
  opt.height = Bound::at_least(4);
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{3, 5}));
  opt.height = Bound::between(3, 4);
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1, 5}));
  opt.height = Bound::at_most(3);
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1}));
  opt.height = Bound{};  // evaluated, nothing rejected
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1, 3, 5}));
}

TEST(FindPeaks, ThresholdUsesBothNeighbours) {
  const std::vector<double> x{0, 3, 1, 5, 2, 4, 0};
  // Thresholds (left, right): p1 (3-0, 3-1) = (3, 2); p3 (5-1, 5-2) = (4, 3);
  // p5 (4-2, 4-0) = (2, 4).
  const auto all = find_peaks(x);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_DOUBLE_EQ(all[0].left_threshold, 3.0);
  EXPECT_DOUBLE_EQ(all[0].right_threshold, 2.0);
  EXPECT_DOUBLE_EQ(all[2].left_threshold, 2.0);
  EXPECT_DOUBLE_EQ(all[2].right_threshold, 4.0);

  PeakOptions opt;
  opt.threshold = Bound::at_least(3);  // the smaller of the two must reach 3: only p3 (min 3)
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{3}));
  opt.threshold = Bound::at_most(3);  // the larger must stay <= 3: only p1 (max 3)
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1}));
  opt.threshold = Bound::between(2, 4);
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1, 3, 5}));
}

TEST(FindPeaks, DistanceKeepsHigherPeaksFirst) {
  // Peaks 1 (5), 3 (6), 5 (4), all 2 apart. A left-to-right sweep would keep
  // 1 and 5; by priority the highest, 3, goes first and removes both
  // neighbours (|3 - 1| = |5 - 3| = 2 < 3).
  const std::vector<double> x{0, 5, 0, 6, 0, 4, 0};
  PeakOptions opt;
  opt.distance = 3;
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{3}));
  // distance is rounded up: 2.5 acts as 3.
  opt.distance = 2.5;
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{3}));
  // A gap equal to the distance is allowed (the test is "< distance").
  opt.distance = 2;
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1, 3, 5}));
}

TEST(FindPeaks, RemovedPeaksDoNotRemoveOthers) {
  // Peaks 1 (4), 4 (5), 7 (6), distance 4. Peak 7 removes 4 (7 - 4 = 3 < 4);
  // 4 is then skipped, so it cannot remove 1, and 1 is 6 from 7: kept.
  const std::vector<double> x{0, 4, 0, 0, 5, 0, 0, 6, 0};
  PeakOptions opt;
  opt.distance = 4;
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{1, 7}));
}

TEST(FindPeaks, DistanceTieGoesToTheLaterPeak) {
  // Equal heights: a stable ascending sort visited from the back takes 3 first.
  PeakOptions opt;
  opt.distance = 3;
  EXPECT_EQ(indices(find_peaks({0, 5, 0, 5, 0}, opt)), (Idx{3}));
}

TEST(FindPeaks, DistanceRunsBeforeProminence) {
  // Index:                   0  1  2  3  4    5    6    7  8
  const std::vector<double> x{0, 3, 0, 5, 4.5, 4.5, 4.5, 6, 0};
  // Peaks 1 (3), 3 (5), 7 (6); the plateau 4..6 rises into 7, so it is no peak.
  // Prominences: p1 3 - max(0, 0) = 3; p3 sits on the shoulder of p7: right
  // minimum 4.5 before x7 = 6 > 5, so 5 - 4.5 = 0.5; p7 6 - 0 = 6.
  // Distance 3 goes first: p7 (nothing within 2), then p3 removes p1
  // (3 - 1 = 2 < 3). Prominence >= 1 then removes p3, leaving only p7; p1
  // does not come back. (Prominence first would have given {1, 7}.)
  PeakOptions opt;
  opt.distance = 3;
  opt.prominence = Bound::at_least(1);
  EXPECT_EQ(indices(find_peaks(x, opt)), (Idx{7}));
  const auto pr = peak_prominences(x, {1, 3, 7});
  EXPECT_EQ(pr.prominences, (std::vector<double>{3, 0.5, 6}));
  EXPECT_EQ(pr.left_bases, (Idx{0, 2, 2}));
  EXPECT_EQ(pr.right_bases, (Idx{2, 4, 8}));
}

TEST(Prominence, WholeSignal) {
  const auto pr = peak_prominences(k_hills, {1, 3, 5, 7});
  EXPECT_EQ(pr.prominences, (std::vector<double>{1, 4, 2, 5}));
  EXPECT_EQ(pr.left_bases, (Idx{0, 0, 4, 6}));
  EXPECT_EQ(pr.right_bases, (Idx{2, 6, 6, 8}));
  // find_peaks fills the same values.
  const auto peaks = find_peaks(k_hills);
  ASSERT_EQ(indices(peaks), (Idx{1, 3, 5, 7}));
  EXPECT_DOUBLE_EQ(peaks[1].prominence, 4.0);
  EXPECT_EQ(peaks[3].left_base, 6u);
}

TEST(Prominence, WindowLength) {
  // wlen 3 -> half 1: p3 searches [2, 4], minima x2 = x4 = 1, prominence 4 - 1 = 3,
  // bases (2, 4); p7 searches [6, 8]: 5 - 0 = 5.
  auto pr = peak_prominences(k_hills, {3, 7}, 3.0);
  EXPECT_EQ(pr.prominences, (std::vector<double>{3, 5}));
  EXPECT_EQ(pr.left_bases, (Idx{2, 6}));
  EXPECT_EQ(pr.right_bases, (Idx{4, 8}));
  // wlen 2.5 rounds up to 3: same.
  EXPECT_EQ(peak_prominences(k_hills, {3}, 2.5).prominences, (std::vector<double>{3}));
  // wlen 5 -> half 2: p3 searches [1, 5], minima still 1: 3. wlen 4 acts as 5.
  EXPECT_EQ(peak_prominences(k_hills, {3}, 5.0).prominences, (std::vector<double>{3}));
  EXPECT_EQ(peak_prominences(k_hills, {3}, 4.0).prominences, (std::vector<double>{3}));
  // wlen 6 -> half 3: p3 searches [0, 6], reaching x0 = x6 = 0: 4.
  EXPECT_EQ(peak_prominences(k_hills, {3}, 6.0).prominences, (std::vector<double>{4}));
  EXPECT_THROW(peak_prominences(k_hills, {3}, 1.0), std::invalid_argument);
}

TEST(Prominence, AnyIndexAndBadIndex) {
  // Index 2 is a valley (x = 1): both neighbours are higher, so both bases are
  // the sample itself and the prominence is 0.
  const auto pr = peak_prominences(k_hills, {2});
  EXPECT_EQ(pr.prominences, (std::vector<double>{0}));
  EXPECT_EQ(pr.left_bases, (Idx{2}));
  EXPECT_EQ(pr.right_bases, (Idx{2}));
  EXPECT_THROW(peak_prominences(k_hills, {9}), std::invalid_argument);
}

TEST(FindPeaks, ProminenceFilter) {
  PeakOptions opt;
  opt.prominence = Bound::at_least(2);  // prominences 1, 4, 2, 5
  EXPECT_EQ(indices(find_peaks(k_hills, opt)), (Idx{3, 5, 7}));
  opt.prominence = Bound::between(2, 4);
  EXPECT_EQ(indices(find_peaks(k_hills, opt)), (Idx{3, 5}));
  opt.wlen = 3;  // p3 drops to 3, still in [2, 4]
  EXPECT_EQ(indices(find_peaks(k_hills, opt)), (Idx{3, 5}));
  opt.prominence = Bound::at_least(3.5);  // with wlen 3: 1, 3, 2, 5
  EXPECT_EQ(indices(find_peaks(k_hills, opt)), (Idx{7}));
}

TEST(Widths, HalfProminence) {
  const auto w = peak_widths(k_hills, {1, 3, 5, 7}, 0.5);
  // p1: line 2 - 1/2 = 1.5 in bases [0, 2].
  //   left stops at the base 0 (x0 = 0 < 1.5): 0 + (1.5 - 0) / (2 - 0) = 0.75
  //   right stops at 2 (x2 = 1 < 1.5):        2 - (1.5 - 1) / (2 - 1) = 1.5   width 0.75
  // p3: line 4 - 4/2 = 2 in [0, 6].
  //   left stops at 2 (x2 = 1):  2 + (2 - 1) / (4 - 1) = 7/3
  //   right stops at 4 (x4 = 1): 4 - (2 - 1) / (4 - 1) = 11/3              width 4/3
  // p5: line 3 - 2/2 = 2 in [4, 6].
  //   left stops at the base 4:  4 + (2 - 1) / (3 - 1) = 4.5
  //   right stops at 6 (x6 = 0): 6 - (2 - 0) / (3 - 0) = 16/3              width 5/6
  // p7: line 5 - 5/2 = 2.5 in [6, 8]: 6 + 2.5/5 = 6.5, 8 - 2.5/5 = 7.5      width 1
  EXPECT_DOUBLE_EQ(w.width_heights[0], 1.5);
  EXPECT_DOUBLE_EQ(w.left_ips[0], 0.75);
  EXPECT_DOUBLE_EQ(w.right_ips[0], 1.5);
  EXPECT_DOUBLE_EQ(w.widths[0], 0.75);
  EXPECT_DOUBLE_EQ(w.width_heights[1], 2.0);
  EXPECT_DOUBLE_EQ(w.left_ips[1], 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.right_ips[1], 11.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.widths[1], 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.left_ips[2], 4.5);
  EXPECT_DOUBLE_EQ(w.right_ips[2], 16.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.widths[2], 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(w.left_ips[3], 6.5);
  EXPECT_DOUBLE_EQ(w.right_ips[3], 7.5);
  EXPECT_DOUBLE_EQ(w.widths[3], 1.0);
}

TEST(Widths, FullProminence) {
  // rel_height 1: the line is at the higher base.
  // p3: line 0; left walks down to the base 0 (x0 = 0 is not below 0, no
  //   interpolation) -> 0; right walks to 6 (x6 = 0) -> 6; width 6.
  // p7: line 0; left base 6, right base 8, both exactly on the line: width 2.
  const auto w = peak_widths(k_hills, {3, 7}, 1.0);
  EXPECT_DOUBLE_EQ(w.width_heights[0], 0.0);
  EXPECT_DOUBLE_EQ(w.left_ips[0], 0.0);
  EXPECT_DOUBLE_EQ(w.right_ips[0], 6.0);
  EXPECT_DOUBLE_EQ(w.widths[0], 6.0);
  EXPECT_DOUBLE_EQ(w.widths[1], 2.0);
  // p5: prominence 2, line 3 - 2 = 1 = x4 (left base, exact) -> 4; right: x6 = 0 < 1,
  //   6 - (1 - 0) / (3 - 0) = 17/3; width 5/3.
  const auto w5 = peak_widths(k_hills, {5}, 1.0);
  EXPECT_DOUBLE_EQ(w5.left_ips[0], 4.0);
  EXPECT_DOUBLE_EQ(w5.right_ips[0], 17.0 / 3.0);
  EXPECT_DOUBLE_EQ(w5.widths[0], 5.0 / 3.0);
}

TEST(Widths, PlateauAndGivenProminenceData) {
  // Plateau [1, 3] of height 2: peak 2, prominence 2, bases (0, 4), line 1:
  // left 0 + (1 - 0) / (2 - 0) = 0.5, right 4 - 0.5 = 3.5, width 3.
  const auto w = peak_widths({0, 2, 2, 2, 0}, {2});
  EXPECT_DOUBLE_EQ(w.widths[0], 3.0);
  EXPECT_DOUBLE_EQ(w.left_ips[0], 0.5);

  // Prominence data from wlen 3 (p3: 3, bases (2, 4)): line 4 - 1.5 = 2.5,
  // left 2 + 1.5/3 = 2.5, right 4 - 1.5/3 = 3.5, width 1.
  const auto pr = peak_prominences(k_hills, {3}, 3.0);
  const auto w3 = peak_widths(k_hills, {3}, 0.5, pr);
  EXPECT_DOUBLE_EQ(w3.left_ips[0], 2.5);
  EXPECT_DOUBLE_EQ(w3.right_ips[0], 3.5);
  EXPECT_DOUBLE_EQ(peak_widths(k_hills, {3}, 0.5, 3.0).widths[0], 1.0);

  jam::signal::Prominences bad = pr;
  std::swap(bad.left_bases[0], bad.right_bases[0]);
  EXPECT_THROW(peak_widths(k_hills, {3}, 0.5, bad), std::invalid_argument);
  EXPECT_THROW(peak_widths(k_hills, {3}, -0.1), std::invalid_argument);
}

TEST(FindPeaks, WidthFilterAndRelHeight) {
  // Half-prominence widths 0.75, 4/3, 5/6, 1.
  PeakOptions opt;
  opt.width = Bound::at_least(1);
  auto peaks = find_peaks(k_hills, opt);
  EXPECT_EQ(indices(peaks), (Idx{3, 7}));
  EXPECT_DOUBLE_EQ(peaks[0].width, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(peaks[0].width_height, 2.0);
  // rel_height 1: widths 1.5 (p1: line 1 = x2; left x0 = 0 < 1: 0 + 1/2 = 0.5,
  // right exactly at 2), 6, 5/3, 2; at most 2 keeps p1, p5 and p7.
  opt.rel_height = 1.0;
  opt.width = Bound::at_most(2);
  peaks = find_peaks(k_hills, opt);
  EXPECT_EQ(indices(peaks), (Idx{1, 5, 7}));
  EXPECT_DOUBLE_EQ(peaks[0].width, 1.5);
}

TEST(FindPeaks, MeasureOnlyWhatIsFilteredOnLikeSciPy) {
  PeakOptions opt;
  opt.measure_all = false;
  auto peaks = find_peaks(k_hills, opt);
  ASSERT_EQ(peaks.size(), 4u);
  EXPECT_DOUBLE_EQ(peaks[1].prominence, 0.0);  // not measured
  EXPECT_DOUBLE_EQ(peaks[1].width, 0.0);
  opt.prominence = Bound{};  // measured, nothing rejected
  peaks = find_peaks(k_hills, opt);
  EXPECT_DOUBLE_EQ(peaks[1].prominence, 4.0);
  EXPECT_DOUBLE_EQ(peaks[1].width, 0.0);
  opt.prominence.reset();
  opt.width = Bound{};  // width needs prominence: both measured
  peaks = find_peaks(k_hills, opt);
  EXPECT_DOUBLE_EQ(peaks[1].prominence, 4.0);
  EXPECT_DOUBLE_EQ(peaks[1].width, 4.0 / 3.0);
}

TEST(FindPeaks, RejectsBadOptions) {
  PeakOptions opt;
  opt.distance = 0.5;
  EXPECT_THROW(find_peaks(k_hills, opt), std::invalid_argument);
  opt = {};
  opt.wlen = 1.0;
  EXPECT_THROW(find_peaks(k_hills, opt), std::invalid_argument);
  opt = {};
  opt.rel_height = -1.0;
  EXPECT_THROW(find_peaks(k_hills, opt), std::invalid_argument);
  opt = {};
  opt.distance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(find_peaks(k_hills, opt), std::invalid_argument);
  opt = {};
  opt.wlen = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(find_peaks(k_hills, opt), std::invalid_argument);
}

// A window or distance past any signal length (inf, 1e300, 2^64) is never cast to an
// integer (undefined behaviour): it means the whole signal, as it does in SciPy.
TEST(FindPeaks, HugeWindowAndDistanceMeanTheWholeSignal) {
  for (const double huge : {std::numeric_limits<double>::infinity(), 1e300, 18446744073709551616.0}) {
    EXPECT_EQ(peak_prominences(k_hills, {1, 3, 5, 7}, huge).prominences,
              peak_prominences(k_hills, {1, 3, 5, 7}).prominences);
    PeakOptions opt;
    opt.distance = huge;  // only the highest peak survives
    EXPECT_EQ(indices(find_peaks(k_hills, opt)), (Idx{7}));
    opt = {};
    opt.wlen = huge;
    opt.prominence = Bound::at_least(0.0);
    const auto peaks = find_peaks(k_hills, opt);
    ASSERT_EQ(peaks.size(), 4u);
    EXPECT_DOUBLE_EQ(peaks[1].prominence, 4.0);
  }
}

}  // namespace test_peaks
