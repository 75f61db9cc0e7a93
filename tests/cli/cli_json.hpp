#pragma once
// Helpers for the JSON that `synth --json` prints: parse exactly one document, read
// matrices back, and check the fields every report must have.
#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "synth_runner.hpp"

namespace smc::cli_test {

/// DIR/report.json of a `synth design` run.
inline nlohmann::json report_of(const std::string& dir) { return nlohmann::json::parse(read_text(dir + "/report.json")); }

/// The value of a scenario's metric in report.json.
inline double metric(const nlohmann::json& scenario, const std::string& name) {
  return scenario.at("metrics").at(name).at("value").get<double>();
}

/// The whole of stdout must be one JSON document (nlohmann rejects trailing text).
inline nlohmann::json parse_stdout(const Run& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "stdout is not exactly one JSON document: " << e.what() << "\n" << describe(r);
  }
  return nlohmann::json();
}

/// Nested arrays of numbers to a matrix (fails the test on nulls or a ragged shape).
inline Eigen::MatrixXd json_to_matrix(const nlohmann::json& j) {
  if (!j.is_array() || j.empty() || !j[0].is_array()) {
    ADD_FAILURE() << "not a nested array: " << j.dump();
    return {};
  }
  const auto rows = static_cast<Eigen::Index>(j.size());
  const auto cols = static_cast<Eigen::Index>(j[0].size());
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const auto& row = j[static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols) {
      ADD_FAILURE() << "ragged matrix: " << j.dump();
      return {};
    }
    for (Eigen::Index k = 0; k < cols; ++k) {
      const auto& v = row[static_cast<std::size_t>(k)];
      if (!v.is_number()) {
        ADD_FAILURE() << "entry (" << i + 1 << "," << k + 1 << ") is not a number: " << j.dump();
        return {};
      }
      m(i, k) = v.get<double>();
    }
  }
  return m;
}

inline bool is_number_or_null(const nlohmann::json& j) { return j.is_number() || j.is_null(); }

/// The solver object every report carries.
inline void expect_solver_fields(const nlohmann::json& doc) {
  ASSERT_TRUE(doc.contains("solver")) << doc.dump(2);
  const auto& s = doc["solver"];
  ASSERT_TRUE(s.is_object()) << doc.dump(2);
  EXPECT_TRUE(s["status"].is_string()) << s.dump(2);
  EXPECT_TRUE(s["backend_code"].is_number_integer()) << s.dump(2);
  EXPECT_TRUE(s["message"].is_string()) << s.dump(2);
  EXPECT_TRUE(s["iterations"].is_number_integer()) << s.dump(2);
  EXPECT_TRUE(is_number_or_null(s["time"])) << s.dump(2);
  EXPECT_TRUE(is_number_or_null(s["primal_objective"])) << s.dump(2);
  EXPECT_TRUE(is_number_or_null(s["dual_objective"])) << s.dump(2);
  ASSERT_TRUE(s["dimacs"].is_array()) << s.dump(2);
  EXPECT_EQ(s["dimacs"].size(), 6U) << s.dump(2);
  for (const auto& e : s["dimacs"]) EXPECT_TRUE(is_number_or_null(e)) << s.dump(2);
}

/// λ_max of the symmetric part.
inline double max_eig(const Eigen::MatrixXd& m) {
  const Eigen::MatrixXd s = 0.5 * (m + m.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}
inline double min_eig(const Eigen::MatrixXd& m) { return -max_eig(-m); }

}  // namespace smc::cli_test
