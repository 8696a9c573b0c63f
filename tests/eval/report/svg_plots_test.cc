#include "eval/report/svg_plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace binpick::eval {
namespace {

TEST(SvgPlotsTest, HistogramPutsEveryValueInOneBin) {
  const std::vector<double> values = {0.0, 0.1, 0.5, 0.99, 1.0, NAN, 0.25};
  const Histogram h = MakeHistogram(values, 4);
  ASSERT_EQ(h.counts.size(), 4u);
  ASSERT_EQ(h.edges.size(), 5u);
  EXPECT_DOUBLE_EQ(h.edges.front(), 0.0);
  EXPECT_DOUBLE_EQ(h.edges.back(), 1.0);
  EXPECT_EQ(std::accumulate(h.counts.begin(), h.counts.end(), std::int64_t{0}), 6);
  EXPECT_EQ(h.counts[0], 2);  // 0, 0.1
  EXPECT_EQ(h.counts[1], 1);  // 0.25
  EXPECT_EQ(h.counts[2], 1);  // 0.5
  EXPECT_EQ(h.counts[3], 2);  // 0.99, 1 (the last bin is closed)
  const Histogram one = MakeHistogram({3.0, 3.0}, 10);
  ASSERT_EQ(one.counts.size(), 1u);
  EXPECT_EQ(one.counts[0], 2);
  EXPECT_TRUE(MakeHistogram({NAN}, 3).counts.empty());
}

TEST(SvgPlotsTest, PlotsAreSvgElementsWithEscapedText) {
  const std::string bars =
      BarChartSvg("a <b>", {{"x&y", 40.0, std::make_pair(30.0, 50.0), "#123456"}}, "rate %", 100.0);
  EXPECT_EQ(bars.rfind("<svg", 0), 0u);
  EXPECT_NE(bars.find("</svg>"), std::string::npos);
  EXPECT_NE(bars.find("a &lt;b&gt;"), std::string::npos);
  EXPECT_NE(bars.find("x&amp;y"), std::string::npos);
  EXPECT_EQ(bars.find("nan"), std::string::npos);
  const std::string hist = HistogramSvg("h", MakeHistogram({1, 2, 2, 3}, 3), "mm");
  EXPECT_EQ(hist.rfind("<svg", 0), 0u);
  EXPECT_NE(hist.find("<rect"), std::string::npos);
  const std::string line =
      LinePlotSvg("s",
                  {{"paper",
                    "#000000",
                    {{1.0, 50.0, 40.0, 60.0}, {2.0, NAN, 0.0, 0.0}, {3.0, 70.0, 60.0, 80.0}}}},
                  "noise", "%", {}, 0.0, 100.0);
  EXPECT_NE(line.find("<polyline"), std::string::npos);
  EXPECT_EQ(line.find("nan"), std::string::npos);
  const std::string stacked = StackedBarSvg("o", {"success", "missed"}, {"#0f0", "#f00"},
                                            {{"paper", {3, 1}}, {"empty", {0, 0}}});
  EXPECT_NE(stacked.find("3 of 4"), std::string::npos);
  EXPECT_NE(stacked.find("no trials"), std::string::npos);
  // Nothing to plot is a small "no data" picture, not an error.
  EXPECT_NE(HistogramSvg("none", Histogram{}, "x").find("no data"), std::string::npos);
  EXPECT_NE(BarChartSvg("none", {}, "y").find("no data"), std::string::npos);
  EXPECT_NE(LinePlotSvg("none", {}, "x", "y").find("no data"), std::string::npos);
}

TEST(SvgPlotsTest, SameInputSameBytes) {
  const Histogram h = MakeHistogram({0.3, 1.7, 2.2, 9.1}, 5);
  EXPECT_EQ(HistogramSvg("t", h, "x"), HistogramSvg("t", h, "x"));
  EXPECT_EQ(FormatNumber(1234.5678), "1235");
  EXPECT_EQ(FormatNumber(NAN), "-");
}

}  // namespace
}  // namespace binpick::eval
