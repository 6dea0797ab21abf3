// `waverley campaign` under `mpirun -np N`: each rank flies a consecutive share of the runs and
// rank 0 gathers the records and writes the outputs, which are then byte for byte those of one
// process with the same seed (campaign/records_json.hpp). Built with OpenMPI when CMake finds
// it (WAVERLEY_HAVE_MPI); without it, or when the program was not started by mpirun, a campaign
// is one process on its threads.
#pragma once

#include "waverley/campaign/campaign.hpp"

#include <vector>

namespace waverley::cli {

class CampaignProcesses {
 public:
  // Joins MPI when the program was started by mpirun (its environment says so); else one process.
  CampaignProcesses();
  ~CampaignProcesses();
  CampaignProcesses(const CampaignProcesses&) = delete;
  CampaignProcesses& operator=(const CampaignProcesses&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // This process's runs of `options`: a consecutive block, the first ranks one run longer when
  // the runs do not divide evenly.
  campaign::CampaignOptions share(campaign::CampaignOptions options) const;
  // Every process's records, merged on rank 0 (the others get an empty result).
  std::vector<campaign::MissionCampaign> gather(std::vector<campaign::MissionCampaign> mine) const;
  // Ends every process after a failure in one (MPI_Abort); returns when single.
  void abort_all(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool joined_ = false;
};

}  // namespace waverley::cli
