// host_sim batch: every scenario of a directory, run as `run` would, with one summary.
#pragma once

#include <string>
#include <vector>

#include "run.hpp"

namespace host_sim {

// host_sim batch SCENARIO_DIR --out DIR: every *.json of the directory (sorted by file name),
// each run as `run` would into DIR/<file stem>/, then DIR/summary.csv and DIR/summary.json.
// Exit: 2 when the directory is unusable (nothing run) or when any scenario was bad input (it is
// reported in its summary row and the batch goes on), else 1 when any scenario's checks failed,
// else 0.
//
// jobs: scenarios run at once, each on a thread of its own (< 1: default_jobs()). The progress
// lines, summary.csv, summary.json and every scenario's files are the same whatever the count,
// apart from the measured times (plan_us when not assumed, NLopt's time_us).
// shard: run only the files whose place in the sorted listing is shard.index modulo
// shard.count (one machine's share of a sweep; summary.json records the shard).
struct Shard {
  int index = 0;
  int count = 1;
};
int batch_command(const std::string& scenario_dir, const std::string& out_dir,
                  const PlanClock& clock, int jobs = 1, const Shard& shard = {});

// "K/N" with 0 <= K < N into shard; false when the text is not that.
bool parse_shard(const std::string& text, Shard& shard);

// host_sim merge DIR... --out DIR: the rows of several batches' summary.json (the shards of a
// sweep, or batches of different directories) as one summary.csv and summary.json, rows sorted
// by file name, counts and exit recomputed; the same files a single batch over everything writes.
// Exit 2 when a summary is unreadable, a shard is missing or given twice, or a file appears in
// two shards; else the merged batch's exit.
int merge_command(const std::vector<std::string>& inputs, const std::string& out_dir);

// std::thread::hardware_concurrency(), or 1 when that is unknown.
int default_jobs();

}  // namespace host_sim
