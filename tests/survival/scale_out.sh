#!/usr/bin/env bash
# ctest checks of survival's scale-out (docs/CLUSTER.md): each compares with an uninterrupted job of the same
# flags, file by file and byte by byte, except the lines of the wall-clock fields (wall_seconds,
# agent_steps_per_second), which no two runs share.
#   scale_out.sh shards SURVIVAL DIR          3 shards (--shard K/3) merged (--merge) = the one job
#   scale_out.sh kill SURVIVAL DIR KILLS SEED a job killed (kill -9) at KILLS moments drawn from SEED, each
#                                             time resumed (--resume), and one resume itself killed = the one job
#   scale_out.sh errors SURVIVAL DIR          what --merge, --resume and --shard refuse: one line, exit code 2,
#                                             nothing written
#   scale_out.sh sweep SURVIVAL DIR           a sweep of 3 points = 3 jobs of the points' configs; its 2 shards
#                                             merged and a killed sweep resumed = the sweep; bad sweep files
#   scale_out.sh mpi SURVIVAL_MPI MPIEXEC DIR [MPIEXEC_FLAGS...]
#                                             mpirun -np 3 survival_mpi = survival, and its --shard/--resume
set -euo pipefail
mode=$1
shift

# The job every check compares with: both schemes, 3 runs each, about 0.1 s in Release (kill: about 1 s).
# EMBEVO_SCALE_OUT_FLAGS replaces them, e.g. with the issue's "--selection both --runs 3 --generations 40
# --seed 21 --threads 2 --quiet".
flags=(--selection both --runs 3 --generations 4 --agents 3 --seed 21 --threads 2 --quiet)
[[ $mode == kill ]] && flags=(--selection both --runs 3 --generations 12 --agents 4 --seed 21 --threads 2
                              --checkpoint-every 2 --quiet)
if [[ -n ${EMBEVO_SCALE_OUT_FLAGS:-} ]]; then read -r -a flags <<<"$EMBEVO_SCALE_OUT_FLAGS"; fi

same_job() {  # same_job A B: the same files, byte-identical except the wall-clock lines
  if ! diff -r -I '"wall_seconds":' -I '"agent_steps_per_second":' "$1" "$2" >/dev/null; then
    echo "scale_out.sh: $2 differs from $1:" >&2
    diff -r -I '"wall_seconds":' -I '"agent_steps_per_second":' "$1" "$2" | head -20 >&2
    exit 1
  fi
}

reference() {  # reference SURVIVAL DIR: the uninterrupted job in DIR/one
  rm -rf "$2/one"
  "$1" "${flags[@]}" --out "$2/one" 2>/dev/null
  [[ -f $2/one/summary.json ]] || { echo "scale_out.sh: the reference job wrote no summary.json" >&2; exit 1; }
}

refused() {  # refused EXPECTED_TEXT NOT_CREATED COMMAND...: exit 2, one line on stderr containing the text
  local expected=$1 not_created=$2
  shift 2
  local status=0
  "$@" 2>"$dir/stderr" >/dev/null || status=$?
  if [[ $status -ne 2 ]]; then echo "scale_out.sh: exit code $status, expected 2: $*" >&2; cat "$dir/stderr" >&2; exit 1; fi
  if [[ $(wc -l <"$dir/stderr") -ne 1 ]] || ! grep -qF -- "$expected" "$dir/stderr"; then
    echo "scale_out.sh: expected one line containing \"$expected\" from: $*; got:" >&2
    cat "$dir/stderr" >&2
    exit 1
  fi
  if [[ -n $not_created && -e $not_created ]]; then echo "scale_out.sh: $not_created was created by: $*" >&2; exit 1; fi
}

case "$mode" in
  shards)
    survival=$1 dir=$2
    mkdir -p "$dir"
    reference "$survival" "$dir"
    rm -rf "$dir/shard1" "$dir/shard2" "$dir/shard3" "$dir/merged"
    for k in 1 2 3; do "$survival" "${flags[@]}" --shard "$k/3" --out "$dir/shard$k" 2>/dev/null; done
    # A shard holds its own slice: runs 0, 3 of the list (embodied 0, centralized 0) for shard 1.
    [[ $(ls "$dir/shard1/runs" | tr '\n' ' ') == "centralized_run000.csv centralized_run000.json embodied_run000.csv embodied_run000.json " ]] ||
      { echo "scale_out.sh: shard 1/3 ran $(ls "$dir/shard1/runs" | tr '\n' ' ')" >&2; exit 1; }
    "$survival" --merge "$dir/shard3" "$dir/shard1" "$dir/shard2" --out "$dir/merged" --quiet 2>/dev/null
    same_job "$dir/one" "$dir/merged"
    ;;

  kill)
    survival=$1 dir=$2 kills=$3 seed=$4
    mkdir -p "$dir"
    start=$(date +%s%N)
    reference "$survival" "$dir"
    duration_ms=$(( ($(date +%s%N) - start) / 1000000 ))
    # A kill between a finished run's last file and its checkpoint's removal: --resume removes that checkpoint
    # unread (here not even a checkpoint's bytes), and the job ends as the one job.
    stale="$dir/stale"
    rm -rf "$stale"
    cp -r "$dir/one" "$stale"
    rm -f "$stale/summary.json" "$stale/generations.csv"
    mkdir -p "$stale/checkpoints"
    echo "not a checkpoint" >"$stale/checkpoints/embodied_run000.ckpt"
    "$survival" --resume "$stale" --quiet 2>"$dir/stderr" ||
      { echo "scale_out.sh: --resume read a finished run's checkpoint:" >&2; cat "$dir/stderr" >&2; exit 1; }
    same_job "$dir/one" "$stale"
    echo "a finished run's checkpoint: removed unread"
    RANDOM=$seed
    for ((i = 1; i <= kills; i++)); do
      job="$dir/killed$i"
      rm -rf "$job"
      "$survival" "${flags[@]}" --out "$job" 2>/dev/null &
      pid=$!
      # A job killed before its job.json exists has written nothing else: it can only be started again. So the
      # moment is drawn after job.json appears, uniform over the job's length.
      until [[ -f $job/job.json ]] || ! kill -0 "$pid" 2>/dev/null; do sleep 0.005; done
      delay_ms=$(( RANDOM % (duration_ms + 1) ))
      sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
      kill -9 "$pid" 2>/dev/null || true
      wait "$pid" 2>/dev/null || true
      finished=$(ls "$job/runs" 2>/dev/null | grep -c '\.json$' || true)
      checkpoints=$(ls "$job/checkpoints" 2>/dev/null | grep -c '\.ckpt$' || true)
      # A checkpoint of an unfinished run: a kill between a run's last file and its checkpoint's removal leaves
      # one of a finished run too, which --resume removes unread.
      unfinished=""
      if (( checkpoints > 0 )); then
        for ckpt in "$job"/checkpoints/*.ckpt; do
          stem=$(basename "$ckpt" .ckpt)
          if [[ ! -f $job/runs/$stem.json ]]; then unfinished=$stem; break; fi
        done
      fi
      if [[ -n $unfinished && -z ${tampered:-} ]]; then
        # A damaged checkpoint (one byte of its state changed) is refused with one line, and nothing runs.
        tampered="$dir/tampered"
        rm -rf "$tampered"
        cp -r "$job" "$tampered"
        file="$tampered/checkpoints/$unfinished.ckpt"
        size=$(stat -c %s "$file")
        printf 'X' | dd of="$file" bs=1 seek=$((size / 2)) conv=notrunc status=none
        refused "a checkpoint whose checksum matches its bytes" "" "$survival" --resume "$tampered"
        echo "a damaged checkpoint: refused"
      fi
      if (( i == 1 )); then
        # The first resume is itself killed halfway, then resumed again.
        "$survival" --resume "$job" --quiet 2>/dev/null &
        pid=$!
        sleep "$(printf '%d.%03d' $((duration_ms / 2000)) $(((duration_ms / 2) % 1000)))"
        kill -9 "$pid" 2>/dev/null || true
        wait "$pid" 2>/dev/null || true
      fi
      "$survival" --resume "$job" --quiet 2>/dev/null
      same_job "$dir/one" "$job"
      echo "kill $i at ${delay_ms} ms of ${duration_ms} ms: $finished run(s) finished and $checkpoints checkpoint(s)" \
        "before it; resumed: identical"
    done
    ;;

  errors)
    survival=$1 dir=$2
    mkdir -p "$dir"
    rm -rf "$dir"/e_*
    "$survival" "${flags[@]}" --shard 1/2 --out "$dir/e_a1" 2>/dev/null
    "$survival" "${flags[@]}" --shard 2/2 --out "$dir/e_a2" 2>/dev/null
    "$survival" "${flags[@]/21/22}" --shard 2/2 --out "$dir/e_b2" 2>/dev/null  # another --seed
    "$survival" "${flags[@]/both/embodied}" --shard 2/2 --out "$dir/e_c2" 2>/dev/null  # another --selection
    refused "is missing: no shard folder given holds runs/embodied_run001.json" "$dir/e_out" \
      "$survival" --merge "$dir/e_a1" --out "$dir/e_out"
    refused "/config.json: expected the configuration of" "$dir/e_out" \
      "$survival" --merge "$dir/e_a1" "$dir/e_b2" --out "$dir/e_out"
    refused "a shard given twice" "$dir/e_out" "$survival" --merge "$dir/e_a1" "$dir/e_a1" --out "$dir/e_out"
    refused "--out: expected a folder other than the shards" "" \
      "$survival" --merge "$dir/e_a1" "$dir/e_a2" --out "$dir/e_a2" --force
    refused "--seed: cannot be given with --merge" "$dir/e_out" \
      "$survival" --merge "$dir/e_a1" "$dir/e_a2" --out "$dir/e_out" --seed 3
    refused "--merge: expected a shard's output folder" "$dir/e_out" \
      "$survival" --merge "$dir/e_a1" "$dir/e_none" --out "$dir/e_out"
    refused "--shard: expected K/N" "$dir/e_out" "$survival" "${flags[@]}" --shard 3/2 --out "$dir/e_out"
    refused "--shard: expected K/N" "$dir/e_out" "$survival" "${flags[@]}" --shard 1/ --out "$dir/e_out"
    refused "--checkpoint-every: cannot be given with --record" "$dir/e_out" \
      "$survival" "${flags[@]}" --checkpoint-every 2 --record "$dir/e_r.replay" --out "$dir/e_out"
    refused "--checkpoint-every: expected an integer in [0, 1000000]" "$dir/e_out" \
      "$survival" "${flags[@]}" --checkpoint-every -1 --out "$dir/e_out"
    refused "--record: cannot be given with --shard" "$dir/e_out" \
      "$survival" "${flags[@]}" --shard 1/2 --record "$dir/e_r.replay" --out "$dir/e_out"
    refused "expected the folder of a survival job to resume" "" "$survival" --resume "$dir/e_none"
    refused "--generations: cannot be given with --resume" "" "$survival" --resume "$dir/e_a1" --generations 9
    mkdir -p "$dir/e_empty"
    refused "e_empty/job.json" "" "$survival" --resume "$dir/e_empty"
    # Runs of another build (its model fingerprint in job.json): neither merged nor resumed.
    cp -r "$dir/e_a2" "$dir/e_m2"
    sed -i 's/"model": "[0-9a-f]*"/"model": "0123456789abcdef"/' "$dir/e_m2/job.json"
    refused "/job.json: expected a shard of the build that ran" "$dir/e_out" \
      "$survival" --merge "$dir/e_a1" "$dir/e_m2" --out "$dir/e_out"
    refused "expected a job of this build's model" "" "$survival" --resume "$dir/e_m2"
    # The merge of shards whose job.json differ (config.json records the first scheme: the same).
    refused "/job.json: expected the flags of" "$dir/e_out" "$survival" --merge "$dir/e_a1" "$dir/e_c2" --out "$dir/e_out"
    ;;

  sweep)
    survival=$1 dir=$2
    mkdir -p "$dir"
    rm -rf "$dir"/sw_*
    cat >"$dir/sweep_file.json" <<'EOF'
{"runs": 2,
 "points": [{"name": "paper", "config": {}},
            {"name": "answers", "config": {"task": {"cooldown_answers": true}}},
            {"name": "seed5", "config": {"run": {"seed": 5}, "evolution": {"generations": 3}}}]}
EOF
    "$survival" "${flags[@]}" --sweep "$dir/sweep_file.json" --out "$dir/sw_all" 2>/dev/null
    [[ -f $dir/sw_all/sweep.json ]] || { echo "scale_out.sh: the sweep wrote no sweep.json" >&2; exit 1; }
    # Each point's folder is the job of its config.json (the flags' model values, then the point's overrides and
    # the sweep's runs) with the same other flags.
    for point in paper answers seed5; do
      "$survival" --selection both --threads 2 --quiet --config "$dir/sw_all/$point/config.json" \
        --out "$dir/sw_job_$point" 2>/dev/null
      same_job "$dir/sw_job_$point" "$dir/sw_all/$point"
    done
    for k in 1 2; do "$survival" "${flags[@]}" --sweep "$dir/sweep_file.json" --shard "$k/2" --out "$dir/sw_shard$k" 2>/dev/null; done
    "$survival" --merge "$dir/sw_shard1" "$dir/sw_shard2" --out "$dir/sw_merged" --quiet 2>/dev/null
    same_job "$dir/sw_all" "$dir/sw_merged"
    # Killed after its first point's runs: resumed, the sweep.
    cp -r "$dir/sw_all" "$dir/sw_killed"
    rm -f "$dir/sw_killed/answers/runs/"*.json "$dir/sw_killed/seed5/runs/centralized_run001.json" \
      "$dir/sw_killed"/*/summary.json "$dir/sw_killed"/*/generations.csv
    "$survival" --resume "$dir/sw_killed" --quiet 2>/dev/null
    same_job "$dir/sw_all" "$dir/sw_killed"
    echo '{"points": [{"name": "a", "config": {"vision": {"fov": 70}}}]}' >"$dir/sw_bad.json"
    refused "sw_bad.json (point a): vision.fov: unknown key" "$dir/sw_out" \
      "$survival" "${flags[@]}" --sweep "$dir/sw_bad.json" --out "$dir/sw_out"
    echo '{"points": [{"name": "a"}, {"name": "a"}]}' >"$dir/sw_bad.json"
    refused "points[1].name: expected a name of its own" "$dir/sw_out" \
      "$survival" "${flags[@]}" --sweep "$dir/sw_bad.json" --out "$dir/sw_out"
    echo '{"points": [{"name": "../up"}]}' >"$dir/sw_bad.json"
    refused "points[0].name: expected a folder name" "$dir/sw_out" \
      "$survival" "${flags[@]}" --sweep "$dir/sw_bad.json" --out "$dir/sw_out"
    ;;

  mpi)
    survival_mpi=$1 mpiexec=$2 dir=$3
    shift 3
    mpi_flags=("$@")
    mkdir -p "$dir"
    survival=$(dirname "$survival_mpi")/survival
    reference "$survival" "$dir"
    rm -rf "$dir/mpi" "$dir/mpi_shard1" "$dir/mpi_shard2" "$dir/mpi_merged"
    "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" "${flags[@]}" --out "$dir/mpi" 2>/dev/null
    same_job "$dir/one" "$dir/mpi"
    for k in 1 2; do "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" "${flags[@]}" --shard "$k/2" --out "$dir/mpi_shard$k" 2>/dev/null; done
    "$survival" --merge "$dir/mpi_shard1" "$dir/mpi_shard2" --out "$dir/mpi_merged" --quiet 2>/dev/null
    same_job "$dir/one" "$dir/mpi_merged"
    # A job with some runs finished and one missing, resumed by 3 ranks.
    rm -f "$dir/mpi/runs/embodied_run001.json" "$dir/mpi/summary.json" "$dir/mpi/generations.csv"
    "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" --resume "$dir/mpi" --quiet 2>/dev/null
    same_job "$dir/one" "$dir/mpi"
    # Checkpoints on 3 ranks: a job that checkpoints every generation = survival's with the same flags; the same
    # job killed (every process, kill -9) once a checkpoint is in its folder, then resumed on 3 ranks, too.
    rm -rf "$dir/one_ck" "$dir/mpi_ck" "$dir/mpi_ck_killed"
    "$survival" "${flags[@]}" --checkpoint-every 1 --out "$dir/one_ck" 2>/dev/null
    "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" "${flags[@]}" --checkpoint-every 1 --out "$dir/mpi_ck" 2>/dev/null
    same_job "$dir/one_ck" "$dir/mpi_ck"
    "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" "${flags[@]}" --checkpoint-every 1 \
      --out "$dir/mpi_ck_killed" 2>/dev/null &
    pid=$!
    until compgen -G "$dir/mpi_ck_killed/checkpoints/*.ckpt" >/dev/null || ! kill -0 "$pid" 2>/dev/null; do
      sleep 0.002
    done
    pkill -9 -f -- "--out $dir/mpi_ck_killed" || true
    wait "$pid" 2>/dev/null || true
    checkpoints=$(ls "$dir/mpi_ck_killed/checkpoints" 2>/dev/null | grep -c '\.ckpt$' || true)
    "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" --resume "$dir/mpi_ck_killed" --quiet 2>/dev/null
    same_job "$dir/one_ck" "$dir/mpi_ck_killed"
    echo "mpi: killed with $checkpoints checkpoint(s) in the folder; resumed on 3 ranks: identical"
    # A sweep of 2 points on 3 ranks = the sweep by survival.
    echo '{"runs": 2, "points": [{"name": "a"}, {"name": "b", "config": {"run": {"seed": 8}}}]}' >"$dir/mpi_sweep.json"
    rm -rf "$dir/mpi_sweep_one" "$dir/mpi_sweep"
    "$survival" "${flags[@]}" --sweep "$dir/mpi_sweep.json" --out "$dir/mpi_sweep_one" 2>/dev/null
    "$mpiexec" "${mpi_flags[@]}" -np 3 "$survival_mpi" "${flags[@]}" --sweep "$dir/mpi_sweep.json" --out "$dir/mpi_sweep" 2>/dev/null
    same_job "$dir/mpi_sweep_one" "$dir/mpi_sweep"
    ;;

  *)
    echo "scale_out.sh: unknown mode $mode (expected shards, kill, errors, sweep or mpi)" >&2
    exit 2
    ;;
esac
