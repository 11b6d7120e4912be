// A finished run as one message (survival_mpi's ranks send it to rank 0, experiment/mpi_runs.hpp): its index in
// the job's run list, its agent-steps and its files, as little-endian 64-bit lengths and the bytes. No MPI here,
// so that it is tested on its own.
#pragma once

#include "survival/experiment/outputs.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace survival::mpi {

// A finished run as it travels to rank 0: its index in the job's run list, its agent-steps and its files.
struct FinishedRun {
  int index = -1;
  std::int64_t agent_steps = 0;
  std::vector<OutputFile> files;
};

namespace detail {

inline void put_u64(std::string& out, std::uint64_t v) {
  char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  out.append(bytes, 8);
}

inline std::uint64_t get_u64(const std::string& in, std::size_t& at) {
  if (at > in.size() || in.size() - at < 8) throw std::runtime_error("survival_mpi: a truncated message");
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  at += 8;
  return v;
}

inline std::string get_bytes(const std::string& in, std::size_t& at) {
  const std::uint64_t n = get_u64(in, at);
  if (n > in.size() - at) throw std::runtime_error("survival_mpi: a truncated message");
  std::string s = in.substr(at, n);
  at += n;
  return s;
}

}  // namespace detail

// Little-endian lengths, then the bytes: index, agent-steps, file count, then each path and content.
inline std::string pack(const FinishedRun& run) {
  std::string out;
  detail::put_u64(out, static_cast<std::uint64_t>(run.index));
  detail::put_u64(out, static_cast<std::uint64_t>(run.agent_steps));
  detail::put_u64(out, run.files.size());
  for (const auto& f : run.files) {
    detail::put_u64(out, f.path.size());
    out += f.path;
    detail::put_u64(out, f.content.size());
    out += f.content;
  }
  return out;
}

inline FinishedRun unpack(const std::string& bytes) {
  std::size_t at = 0;
  FinishedRun run;
  run.index = static_cast<int>(detail::get_u64(bytes, at));
  run.agent_steps = static_cast<std::int64_t>(detail::get_u64(bytes, at));
  const std::uint64_t n = detail::get_u64(bytes, at);
  for (std::uint64_t i = 0; i < n; ++i) {
    OutputFile f;
    f.path = detail::get_bytes(bytes, at);
    f.content = detail::get_bytes(bytes, at);
    run.files.push_back(std::move(f));
  }
  if (at != bytes.size()) throw std::runtime_error("survival_mpi: a message with trailing bytes");
  return run;
}

}  // namespace survival::mpi
