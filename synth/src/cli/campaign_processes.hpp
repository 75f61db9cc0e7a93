#pragma once
// `synth campaign` under an MPI launcher (mpirun -n K, srun): joins the job and provides the
// MPI transport of verify::SampleExchange (verify/sample_exchange.hpp), so the K processes
// share the samples and rank 0 writes the merged result. Built with SMCSYNTH_WITH_MPI; without
// it, a launch with K > 1 is refused rather than running K copies that overwrite each other.
#include <memory>

#include "smc/verify/sample_exchange.hpp"

namespace smc::synth::cli {

/// Number of processes the launcher that started this one reports in its environment
/// (OMPI_COMM_WORLD_SIZE under mpirun, PMI_SIZE, SLURM_NTASKS under srun), 1 if none.
unsigned launched_processes();

/// This process's place in the campaign's job: exchange is null for a plain single process.
struct CampaignProcesses {
  std::unique_ptr<verify::SampleExchange> exchange;  ///< MPI_COMM_WORLD, finalised with it
  unsigned rank() const { return exchange ? exchange->rank() : 0U; }
  unsigned size() const { return exchange ? exchange->size() : 1U; }
};

/// Joins the MPI job when a launcher started this process (MPI_Init; MPI_Finalize when the
/// result is destroyed). Throws std::invalid_argument when launched as one of several
/// processes by a synth built without MPI.
CampaignProcesses join_campaign_processes();

}  // namespace smc::synth::cli
