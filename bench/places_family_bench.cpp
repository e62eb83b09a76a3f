// Place categories on many simulated warehouses: for each run folder (`semmap simulate` output with
// robotK/scans and robotK/places.csv) the adjusted Rand index against each label column, at the
// labels' own category count, for the seed's descriptor (NDT histogram) and for the NDT histogram
// with openness at each given weight. Prints a markdown row per run, then the median and worst per
// descriptor. Descriptors are computed once per scan; the weights only rescale them
// (places::combined_descriptor, as the tool and the component combine them).
// Usage: places_family_bench [--robot robot1] [--every N] [--cell M] [--weights 0.3,0.5] RUN_DIR...
//   (bench/family_places.sh simulates the generated worlds; docs/methods/places.md, "Evaluation")
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "semmap/core/pcd.hpp"
#include "semmap/places/ndt_histogram.hpp"
#include "semmap/places/openness.hpp"
#include "semmap/places/place_descriptor.hpp"
#include "semmap/places/place_hierarchy.hpp"
#include "semmap/places/place_labels.hpp"
#include "semmap/places/rand_index.hpp"

namespace {

namespace fs = std::filesystem;
using semmap::places::LabelAgreement;

struct RunDescriptors {
  std::string name;
  std::vector<Eigen::VectorXd> ndt, openness;
  std::map<std::string, std::vector<int>> truth;  // label column -> id per scan (columns with > 1 label)
};

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stod(item));
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot = "robot1";
  int every = 1;
  semmap::places::NdtHistogramOptions ndt_options;
  semmap::places::OpennessOptions openness_options;
  std::vector<double> weights = {0.5};
  std::vector<std::string> runs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "places_family_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--robot") robot = value();
    else if (a == "--every") every = std::stoi(value());
    else if (a == "--cell") ndt_options.cell_m = std::stod(value());
    else if (a == "--weights") weights = parse_list(value());
    else runs.push_back(a);
  }
  if (runs.empty() || every < 1) {
    std::fprintf(stderr, "usage: places_family_bench [--robot robot1] [--every N] [--cell M] [--weights W,...] RUN_DIR...\n");
    return 2;
  }

  std::vector<RunDescriptors> data;
  for (const std::string& run : runs) {
    const fs::path scans_dir = fs::path(run) / robot / "scans";
    const fs::path labels_csv = fs::path(run) / robot / "places.csv";
    if (!fs::is_directory(scans_dir) || !fs::exists(labels_csv)) {
      std::fprintf(stderr, "places_family_bench: %s: no %s/scans or %s/places.csv: skipped\n", run.c_str(), robot.c_str(),
                   robot.c_str());
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(scans_dir)) {
      if (e.path().extension() == ".pcd") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    const semmap::places::PlaceLabels labels = semmap::places::read_place_labels(labels_csv.string());
    RunDescriptors d;
    d.name = run;
    std::map<std::string, std::vector<std::string>> names;
    for (std::size_t i = 0; i < files.size(); i += static_cast<std::size_t>(every)) {
      const std::string stem = files[i].stem().string();
      if (stem.empty() || stem.find_first_not_of("0123456789") != std::string::npos) continue;  // not NNNNNN.pcd
      const auto row = labels.by_seq.find(std::stoull(stem));
      if (row == labels.by_seq.end()) continue;
      const semmap::PointCloud scan = semmap::read_pcd(files[i].string());
      d.ndt.push_back(semmap::places::ndt_histogram(scan, ndt_options).bins);
      d.openness.push_back(semmap::places::openness_histogram(scan, openness_options));
      for (const std::string& c : labels.columns) names[c].push_back(row->second.at(c));
    }
    for (const auto& [column, values] : names) {
      const std::vector<int> ids = semmap::places::label_ids(values);
      if (std::set<int>(ids.begin(), ids.end()).size() > 1) d.truth[column] = ids;
    }
    std::fprintf(stderr, "places_family_bench: %s: %zu scans\n", run.c_str(), d.ndt.size());
    data.push_back(std::move(d));
  }

  // Descriptor variants: the seed's, then NDT histogram + openness at each weight.
  std::vector<std::string> variant_names = {"ndt_histogram"};
  for (double w : weights) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "+openness w=%.2f", w);
    variant_names.push_back(buf);
  }
  std::set<std::string> columns;
  for (const RunDescriptors& d : data) {
    for (const auto& [c, ids] : d.truth) columns.insert(c);
  }
  std::printf("| run | scans | labels |");
  for (const std::string& column : columns) {
    for (const std::string& v : variant_names) std::printf(" ARI %s %s |", column.c_str(), v.c_str());
  }
  std::printf("\n|---|---|---|");
  for (std::size_t i = 0; i < columns.size() * variant_names.size(); ++i) std::printf("---|");
  std::printf("\n");
  std::map<std::string, std::map<std::string, std::vector<double>>> scores;  // column -> variant -> ARI per run
  for (const RunDescriptors& d : data) {
    std::string label_counts;
    for (const auto& [c, ids] : d.truth) {
      label_counts += c + " " + std::to_string(std::set<int>(ids.begin(), ids.end()).size()) + " ";
    }
    std::printf("| %s | %zu | %s|", d.name.c_str(), d.ndt.size(), label_counts.c_str());
    for (const std::string& column : columns) {
      const auto truth = d.truth.find(column);
      for (std::size_t v = 0; v < variant_names.size(); ++v) {
        if (truth == d.truth.end()) {
          std::printf(" - |");
          continue;
        }
        std::vector<Eigen::VectorXd> descriptors;
        for (std::size_t i = 0; i < d.ndt.size(); ++i) {
          if (v == 0) {
            descriptors.push_back(d.ndt[i]);
          } else {
            descriptors.push_back(semmap::places::combined_descriptor(d.ndt[i], d.openness[i], weights[v - 1]));
          }
        }
        const auto tree = semmap::places::categorise_places(descriptors, 1e-9);
        const std::optional<LabelAgreement> a = semmap::places::agreement_at_label_count(tree, truth->second);
        const double ari = a ? a->ari : 0.0;
        scores[column][variant_names[v]].push_back(ari);
        if (a && a->categories != a->labels) std::printf(" %.3f (%d cat.) |", ari, a->categories);
        else std::printf(" %.3f |", ari);
      }
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  for (const std::string& column : columns) {
    for (const std::string& v : variant_names) {
      const std::vector<double>& s = scores[column][v];
      if (s.empty()) continue;
      std::printf("%s, %s: median ARI %.3f, worst %.3f over %zu runs\n", column.c_str(), v.c_str(), median(s),
                  *std::min_element(s.begin(), s.end()), s.size());
    }
  }
  return 0;
}
