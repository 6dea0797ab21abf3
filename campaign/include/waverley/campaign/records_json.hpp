// A campaign's records as JSON, exactly (doubles round-trip), and the merge of shares flown by
// separate processes: how an MPI campaign gathers its ranks' runs into the one result a single
// process would have produced.
#pragma once

#include "waverley/campaign/campaign.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace waverley::campaign {

nlohmann::json records_to_json(const std::vector<MissionCampaign>& missions);
// Throws waverley::Error (kParseError) for a document records_to_json did not write.
std::vector<MissionCampaign> records_from_json(const nlohmann::json& j);

// The shares of one campaign (the same missions and options, disjoint consecutive run ranges,
// in run order) as one: runs concatenated per mission, the shared plans' summaries from the first
// share (every process plans them alike), hindsight's recomputed from all its runs, planning times
// the mean over the shares.
std::vector<MissionCampaign> merge_shares(const std::vector<std::vector<MissionCampaign>>& shares);

}  // namespace waverley::campaign
