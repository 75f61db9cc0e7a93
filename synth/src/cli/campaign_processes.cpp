#include "campaign_processes.hpp"

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(SMCSYNTH_WITH_MPI)
#include <mpi.h>
#endif

namespace smc::synth::cli {
namespace {

/// A positive integer environment variable, 0 if unset or not one.
unsigned env_count(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const unsigned long n = std::strtoul(v, &end, 10);
  if (end == nullptr || *end != '\0' || n == 0 || n > 1000000UL) return 0;
  return static_cast<unsigned>(n);
}

#if defined(SMCSYNTH_WITH_MPI)

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    PMPI_Error_string(code, text, &length);
    throw std::runtime_error(std::string(call) + " failed: " + std::string(text, static_cast<std::size_t>(length)));
  }
}

/// verify::SampleExchange over MPI_COMM_WORLD: MPI_Gather of the sizes and MPI_Gatherv of the
/// bytes to rank 0; MPI_Bcast of rank 0's size, then of its bytes. Owns the MPI session.
///
/// Every call goes through the standard profiling names (PMPI_*): Debian's sequential MUMPS,
/// which Ipopt links, exports dummy MPI_Init, MPI_Comm_rank and MPI_Finalize that would
/// otherwise interpose on OpenMPI's (MPI_Init then returns without initialising anything).
class MpiSampleExchange final : public verify::SampleExchange {
 public:
  MpiSampleExchange() {
    int initialised = 0;
    check(PMPI_Initialized(&initialised), "MPI_Initialized");
    if (initialised == 0) check(PMPI_Init(nullptr, nullptr), "MPI_Init");
    int rank = 0, size = 1;
    check(PMPI_Comm_rank(MPI_COMM_WORLD, &rank), "MPI_Comm_rank");
    check(PMPI_Comm_size(MPI_COMM_WORLD, &size), "MPI_Comm_size");
    rank_ = static_cast<unsigned>(rank);
    size_ = static_cast<unsigned>(size);
  }
  MpiSampleExchange(const MpiSampleExchange&) = delete;
  MpiSampleExchange& operator=(const MpiSampleExchange&) = delete;
  ~MpiSampleExchange() override {
    int finalised = 0;
    PMPI_Finalized(&finalised);
    if (finalised == 0) PMPI_Finalize();
  }
  unsigned rank() const override { return rank_; }
  unsigned size() const override { return size_; }

  std::vector<std::vector<char>> gather_bytes(const std::vector<char>& bytes) override {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
      throw std::runtime_error("MPI exchange: rank " + std::to_string(rank_) + " sends " + std::to_string(bytes.size()) +
                               " bytes at once, beyond MPI's int counts; use a smaller campaign batch");
    }
    int mine = static_cast<int>(bytes.size());
    std::vector<int> counts(rank_ == 0 ? size_ : 0);
    check(PMPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    std::vector<int> offsets(counts.size());
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      if (total > static_cast<std::size_t>(INT_MAX - counts[r])) {
        throw std::runtime_error("MPI exchange: the ranks send more than INT_MAX bytes at once to rank 0; use a smaller campaign batch");
      }
      offsets[r] = static_cast<int>(total);
      total += static_cast<std::size_t>(counts[r]);
    }
    std::vector<char> all(total);
    check(PMPI_Gatherv(bytes.data(), mine, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
                      MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::vector<char>> out;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      const auto* first = all.data() + offsets[r];
      out.emplace_back(first, first + counts[r]);
    }
    return out;
  }

  std::vector<char> broadcast_bytes(const std::vector<char>& bytes) override {
    if (rank_ == 0 && bytes.size() > static_cast<std::size_t>(INT_MAX)) {
      throw std::runtime_error("MPI exchange: rank 0 broadcasts " + std::to_string(bytes.size()) +
                               " bytes at once, beyond MPI's int counts");
    }
    int count = rank_ == 0 ? static_cast<int>(bytes.size()) : 0;
    check(PMPI_Bcast(&count, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::vector<char> out = rank_ == 0 ? bytes : std::vector<char>(static_cast<std::size_t>(count));
    if (count > 0) check(PMPI_Bcast(out.data(), count, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return out;
  }

 private:
  unsigned rank_ = 0;
  unsigned size_ = 1;
};

#endif

}  // namespace

unsigned launched_processes() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"}) {
    if (const unsigned n = env_count(name); n > 0) return n;
  }
  return 1;
}

CampaignProcesses join_campaign_processes() {
  CampaignProcesses p;
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_RANK") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr;
#if defined(SMCSYNTH_WITH_MPI)
  if (launched) p.exchange = std::make_unique<MpiSampleExchange>();
#else
  if (launched && launched_processes() > 1) {
    throw std::invalid_argument("started as one of " + std::to_string(launched_processes()) +
                                " processes by an MPI launcher, but this synth was built without MPI "
                                "(configure with -DSMCSYNTH_WITH_MPI=ON, docs/campaigns.md)");
  }
#endif
  return p;
}

}  // namespace smc::synth::cli
