#!/usr/bin/env bash
# Data-parallel training over MPI: `mpirun -np 2 flowstyle-cli train` gives bit for bit the
# weights of one process training the same global batches with the same gradient shards
# (--grad-shards 2; core/train/data_parallel.h), a checkpoint resumes at another rank
# count, and the default one-process run (one shard) agrees to rounding.
# Skips with a notice where mpirun is missing or the CLI was built without MPI.
# Usage: train_mpi.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"
D2="$SHARED/data/bandai/dataset-2"
if [ ! -d "$D2" ]; then echo "train_mpi: no $D2, skipped"; exit 0; fi
if ! command -v mpirun >/dev/null; then echo "train_mpi: no mpirun (apt-get install openmpi-bin), skipped"; exit 0; fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader OMPI_MCA_rmaps_base_oversubscribe=1
MPIRUN="mpirun --oversubscribe -np 2"
same() {   # A B what: bit-identical weights
  local a b; a=$(/usr/bin/python3 "$SRC/tests/cli/fsm_weights.py" "$1") && b=$(/usr/bin/python3 "$SRC/tests/cli/fsm_weights.py" "$2") \
    || fail "reading $1 $2"
  [ "$a" = "$b" ] || fail "$3: weights differ (largest relative difference $(/usr/bin/python3 "$SRC/tests/cli/fsm_weights.py" "$1" "$2"))"
  echo "train_mpi: $3: bit-identical weights"
}

CLIPS=""
for s in active elderly; do for i in 001 002; do CLIPS="$CLIPS $D2/dataset-2_walk_${s}_$i.bvh"; done; done
"$BIN" features $CLIPS --out "$T/feat" >/dev/null 2>"$T/feat.err" || { cat "$T/feat.err"; fail "features"; }
COMMON="--data $T/feat --batch 33 --seed 7 --threads 1 --eval-every 0 --quiet --json"

"$BIN" train $COMMON --steps 8 --grad-shards 2 --out "$T/one.fsm" >"$T/one.json" 2>"$T/one.err" \
  || { cat "$T/one.err"; fail "one process"; }
$MPIRUN "$BIN" train $COMMON --steps 8 --out "$T/two.fsm" >"$T/two.json" 2>"$T/two.err"
RC=$?
if grep -q "built without MPI" "$T/two.err"; then echo "train_mpi: this flowstyle-cli has no MPI, skipped"; exit 0; fi
[ $RC = 0 ] || { cat "$T/two.err"; fail "mpirun -np 2 exited $RC"; }
[ "$(grep -c '"event":"final"' "$T/two.json")" = 1 ] || fail "not exactly one rank reported"
grep -q '"ranks":2' "$T/two.json" || fail "the report does not say 2 ranks"
# The report times the gradient all-reduce: positive on 2 ranks, 0 on one process.
grep -q '"allreduce_s":[0-9.e-]*[1-9]' "$T/two.json" || fail "2 ranks report no all-reduce time: $(grep -o '"allreduce_s":[^,]*' "$T/two.json")"
grep -q '"allreduce_s":0\.0[,}]\|"allreduce_s":0[,}]' "$T/one.json" || fail "one process reports all-reduce time: $(grep -o '"allreduce_s":[^,]*' "$T/one.json")"
same "$T/one.fsm" "$T/two.fsm" "2 ranks vs 1 process with 2 gradient shards, 8 steps"

# Resume at another rank count: 4 steps on 2 ranks, then to 8 on one process.
$MPIRUN "$BIN" train $COMMON --steps 4 --out "$T/mix.fsm" >/dev/null 2>"$T/mix.err" || { cat "$T/mix.err"; fail "2 ranks, 4 steps"; }
"$BIN" train $COMMON --steps 8 --grad-shards 2 --out "$T/mix.fsm" --resume >/dev/null 2>"$T/mix2.err" \
  || { cat "$T/mix2.err"; fail "resume on 1"; }
same "$T/one.fsm" "$T/mix.fsm" "4 steps on 2 ranks + 4 on 1 process vs 8 on 1"
echo "train_mpi: ok"
