#include "campaign_mpi.hpp"

#include "waverley/campaign/records_json.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>

#if WAVERLEY_HAVE_MPI
#include <mpi.h>
#endif

namespace waverley::cli {
#if WAVERLEY_HAVE_MPI
namespace {

// mpirun (OpenMPI) and other PMIx launchers put these in each rank's environment. Joining MPI
// from a program not started by a launcher (a singleton) would start a daemon for nothing.
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

}  // namespace
#endif

CampaignProcesses::CampaignProcesses() {
#if WAVERLEY_HAVE_MPI
  if (!launched_by_mpirun()) return;
  MPI_Init(nullptr, nullptr);
  joined_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

CampaignProcesses::~CampaignProcesses() {
#if WAVERLEY_HAVE_MPI
  if (joined_) MPI_Finalize();
#endif
}

campaign::CampaignOptions CampaignProcesses::share(campaign::CampaignOptions options) const {
  const int base = options.runs / size_, extra = options.runs % size_;
  options.first_run = rank_ * base + std::min(rank_, extra);
  options.run_count = base + (rank_ < extra ? 1 : 0);
  return options;
}

std::vector<campaign::MissionCampaign> CampaignProcesses::gather(
    std::vector<campaign::MissionCampaign> mine) const {
  if (size_ == 1) return mine;
#if WAVERLEY_HAVE_MPI
  const std::string text = campaign::records_to_json(mine).dump();
  int length = static_cast<int>(text.size());
  std::vector<int> lengths(static_cast<std::size_t>(size_));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<std::size_t>(size_), 0);
  std::string all;
  if (root()) {
    for (int r = 1; r < size_; ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
    all.resize(static_cast<std::size_t>(offsets.back() + lengths.back()));
  }
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
              0, MPI_COMM_WORLD);
  if (!root()) return {};
  std::vector<std::vector<campaign::MissionCampaign>> shares;
  for (int r = 0; r < size_; ++r) {
    shares.push_back(campaign::records_from_json(nlohmann::json::parse(
        all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lengths[r])))));
  }
  return campaign::merge_shares(shares);
#else
  return mine;
#endif
}

void CampaignProcesses::abort_all(int code) const {
#if WAVERLEY_HAVE_MPI
  if (joined_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#else
  (void)code;
#endif
}

}  // namespace waverley::cli
