// The campaign's SVG plots (written per mission by write_campaign_outputs): self-contained SVG
// text, one colour per policy (Okabe-Ito, colour-blind safe).
#pragma once

#include "waverley/campaign/report.hpp"

#include <string>

namespace waverley::campaign {

// The reward distribution per policy.
std::string reward_distribution_svg(const MissionCampaign& campaign);
// The stranded rate against the mean reward per policy, with both 95 % intervals.
std::string stranded_vs_reward_svg(const MissionCampaign& campaign);

}  // namespace waverley::campaign
