// `synth campaign` beyond one process. In a build with SMCSYNTH_WITH_MPI (SMCSYNTH_MPIEXEC is
// the launcher): `mpirun -n 2 synth campaign` shares the samples and its merged campaign.json
// and worst.json equal a one-process run's, apart from the timing and process counts; with
// --worst-case the ranks share the search too, deterministically. In a
// build without MPI: a launch as one of several processes is refused with one line.
#include <cstdlib>
#include <string>

#include "cli_json.hpp"
#include "synth_runner.hpp"

namespace {

using smc::cli_test::describe;
using smc::cli_test::make_temp_dir;
using smc::cli_test::read_text;
using smc::cli_test::run_synth;

const std::string kEha = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/eha_case3.toml";

#if defined(SMCSYNTH_MPIEXEC)

/// campaign.json without what legitimately differs between the runs.
nlohmann::json statistics_of(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(read_text(path));
  for (const char* key : {"threads", "processes", "seconds"}) j.erase(key);
  return j;
}

TEST(MpiCampaign, TwoRanksGiveTheOneProcessStatisticsBitForBit) {
  const std::string dir = make_temp_dir();
  const std::string common = " " + kEha + " --samples 40 --seed 9 --quiet";
  const auto single = run_synth({"campaign", kEha, "-o", dir + "/one", "--samples", "40", "--seed", "9", "--threads", "2",
                                 "--quiet"});
  ASSERT_EQ(single.exit_code, 0) << describe(single);
  // Root in CI containers; --oversubscribe: two ranks even where fewer slots are detected.
  const std::string mpirun = std::string(SMCSYNTH_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 2 " +
                             SMCSYNTH_SYNTH_EXE + " campaign" + common + " --threads 1 -o " + dir + "/two";
  std::string out;
  const int status = smc::cli_test::shell(mpirun, &out);
  ASSERT_EQ(status, 0) << mpirun << "\n" << out;
  EXPECT_NE(out.find("40 samples: 40 passed"), std::string::npos) << out;
  EXPECT_NE(out.find("2 processes x 1 thread"), std::string::npos) << out;
  EXPECT_EQ(out.find("40 samples:"), out.rfind("40 samples:")) << "only rank 0 reports\n" << out;

  const nlohmann::json two = nlohmann::json::parse(read_text(dir + "/two/campaign.json"));
  EXPECT_EQ(two.at("processes"), 2);
  EXPECT_EQ(statistics_of(dir + "/two/campaign.json"), statistics_of(dir + "/one/campaign.json"));
  EXPECT_EQ(read_text(dir + "/two/worst.json"), read_text(dir + "/one/worst.json"));
}

TEST(MpiCampaign, TwoRanksShareTheWorstCaseSearchDeterministically) {
  const std::string dir = make_temp_dir();
  const auto launch = [&](const std::string& out_dir) {
    const std::string mpirun = std::string(SMCSYNTH_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 2 " +
                               SMCSYNTH_SYNTH_EXE + " campaign " + kEha + " --samples 12 --seed 4 --threads 1" +
                               " --worst-case --quiet -o " + out_dir;
    std::string out;
    const int status = smc::cli_test::shell(mpirun, &out);
    EXPECT_EQ(status, 0) << mpirun << "\n" << out;
    EXPECT_NE(out.find("on 2 processes"), std::string::npos) << out;
    EXPECT_EQ(out.find("worst case:"), out.rfind("worst case:")) << "only rank 0 reports\n" << out;
    nlohmann::json j = nlohmann::json::parse(read_text(out_dir + "/campaign.json"));
    EXPECT_GT(j.at("worst_case").at("seconds").get<double>(), 0.0);
    j["worst_case"].erase("seconds");
    return j;
  };
  const nlohmann::json first = launch(dir + "/a");
  const nlohmann::json second = launch(dir + "/b");
  const nlohmann::json& w = first.at("worst_case");
  EXPECT_EQ(w.at("processes"), 2);
  EXPECT_GT(w.at("evaluations").get<int>(), 12);
  // The campaign's worst sample is one of the local starts, so the search is at least as bad.
  EXPECT_LE(w.at("min_margin").get<double>(), first.at("worst").at(0).at("min_margin").get<double>());
  EXPECT_EQ(w, second.at("worst_case"));  // deterministic for a given number of ranks
  EXPECT_EQ(read_text(dir + "/a/worst.json"), read_text(dir + "/b/worst.json"));
  EXPECT_NE(read_text(dir + "/a/worst.json").find("worst-case search"), std::string::npos);
}

TEST(MpiCampaign, AnUnwritableOutputDirectoryStopsEveryRankWithOneError) {
  const std::string dir = make_temp_dir();
  const std::string file = smc::cli_test::write_text(dir, "not_a_dir", "x");
  const std::string mpirun = std::string(SMCSYNTH_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 2 " +
                             SMCSYNTH_SYNTH_EXE + " campaign " + kEha + " --samples 4 --quiet -o " + file + "/sub";
  std::string out;
  const int status = smc::cli_test::shell(mpirun, &out);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("--out: cannot create directory"), std::string::npos) << out;
}

#else

TEST(MpiCampaign, ABuildWithoutMpiRefusesToRunAsOneOfSeveralRanks) {
  ASSERT_EQ(::setenv("OMPI_COMM_WORLD_SIZE", "3", 1), 0);
  const auto r = run_synth({"campaign", kEha, "-o", make_temp_dir() + "/x", "--samples", "4", "--quiet"});
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("built without MPI"), std::string::npos) << describe(r);
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << describe(r);
}

#endif

}  // namespace
