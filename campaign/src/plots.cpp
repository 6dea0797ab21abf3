#include "waverley/campaign/plots.hpp"

#include "waverley/core/svg.hpp"

#include <algorithm>
#include <vector>

namespace waverley::campaign {
namespace {

using core::fixed;
using core::Svg;

// One colour per policy, in kPolicyNames order (colour-blind safe: Okabe-Ito).
const char* policy_colour(Policy p) {
  switch (p) {
    case Policy::kFixedMargin:
      return "#E69F00";
    case Policy::kPaper:
      return "#56B4E9";
    case Policy::kWaverley:
      return "#009E73";
    case Policy::kHindsight:
      return "#999999";
  }
  return "#000000";
}

}  // namespace

std::string reward_distribution_svg(const MissionCampaign& campaign) {
  const std::vector<PolicySummary> summaries = summarise(campaign);
  constexpr int kWidth = 640, kRow = 80, kLeft = 110, kRight = 20, kTop = 30, kBins = 30;
  const int height = kTop + kRow * static_cast<int>(summaries.size()) + 40;
  double top = 1.0;
  for (const RunRecord& r : campaign.runs) top = std::max(top, r.reward);
  Svg svg(kWidth, height);
  svg.text(kWidth / 2.0, 18, campaign.name + ": reward per run, by policy", "middle", 13);
  const double plot_w = kWidth - kLeft - kRight;
  auto x_of = [&](double reward) { return kLeft + plot_w * reward / top; };
  for (std::size_t p = 0; p < summaries.size(); ++p) {
    const PolicySummary& s = summaries[p];
    const double y0 = kTop + kRow * static_cast<double>(p);
    std::vector<int> counts(kBins, 0);
    for (const RunRecord* r : runs_of(campaign, s.policy)) {
      const int bin = std::min(kBins - 1, static_cast<int>(r->reward / top * kBins));
      ++counts[static_cast<std::size_t>(std::max(0, bin))];
    }
    const int most = std::max(1, *std::max_element(counts.begin(), counts.end()));
    for (int b = 0; b < kBins; ++b) {
      const double h =
          (kRow - 24) * counts[static_cast<std::size_t>(b)] / static_cast<double>(most);
      svg.rect(kLeft + plot_w * b / kBins + 0.5, y0 + kRow - 14 - h, plot_w / kBins - 1.0, h,
               policy_colour(s.policy));
    }
    svg.line(kLeft, y0 + kRow - 14, kLeft + plot_w, y0 + kRow - 14, "#333333");
    svg.line(x_of(s.reward.mean), y0 + 6, x_of(s.reward.mean), y0 + kRow - 14, "#000000", 1.5);
    svg.text(kLeft - 8, y0 + kRow / 2.0 - 4, std::string(to_string(s.policy)), "end");
    svg.text(kLeft - 8, y0 + kRow / 2.0 + 10,
             "mean " + fixed(s.reward.mean, 2) + " (n=" + std::to_string(s.runs) + ")", "end", 9);
  }
  const double axis = kTop + kRow * static_cast<double>(summaries.size());
  for (int t = 0; t <= 4; ++t) {
    const double v = top * t / 4.0;
    svg.text(x_of(v), axis + 2, fixed(v, top >= 10 ? 0 : 1), "middle", 10);
  }
  svg.text(kLeft + plot_w / 2.0, axis + 22, "reward collected", "middle");
  return svg.finish();
}

std::string stranded_vs_reward_svg(const MissionCampaign& campaign) {
  const std::vector<PolicySummary> summaries = summarise(campaign);
  constexpr int kWidth = 560, kHeight = 400, kLeft = 70, kRight = 30, kTop = 40, kBottom = 50;
  double x_top = 0.01, y_top = 1.0;
  for (const PolicySummary& s : summaries) {
    x_top = std::max(x_top, s.stranded_wilson95.high * 1.1);
    y_top = std::max(y_top, s.reward.ci95.high * 1.1);
  }
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto x_of = [&](double rate) { return kLeft + plot_w * rate / x_top; };
  auto y_of = [&](double reward) { return kTop + plot_h * (1.0 - reward / y_top); };
  Svg svg(kWidth, kHeight);
  svg.text(kWidth / 2.0, 20, campaign.name + ": stranded rate against mean reward", "middle", 13);
  svg.line(kLeft, kTop + plot_h, kLeft + plot_w, kTop + plot_h, "#333333");
  svg.line(kLeft, kTop, kLeft, kTop + plot_h, "#333333");
  for (int t = 0; t <= 4; ++t) {
    svg.text(x_of(x_top * t / 4.0), kTop + plot_h + 14, fixed(100.0 * x_top * t / 4.0, 2) + " %",
             "middle", 10);
    svg.text(kLeft - 6, y_of(y_top * t / 4.0) + 4, fixed(y_top * t / 4.0, 1), "end", 10);
  }
  svg.text(kLeft + plot_w / 2.0, kHeight - 12, "runs stranded (95 % Wilson interval)", "middle");
  svg.text(16, kTop + plot_h / 2.0, "reward", "middle");
  for (const PolicySummary& s : summaries) {
    const char* colour = policy_colour(s.policy);
    const double x = x_of(s.stranded_rate), y = y_of(s.reward.mean);
    svg.line(x_of(s.stranded_wilson95.low), y, x_of(s.stranded_wilson95.high), y, colour, 2.0);
    svg.line(x, y_of(s.reward.ci95.low), x, y_of(s.reward.ci95.high), colour, 2.0);
    svg.circle(x, y, 4.5, colour);
    svg.text(x + 8, y - 8, std::string(to_string(s.policy)));
  }
  return svg.finish();
}

}  // namespace waverley::campaign
