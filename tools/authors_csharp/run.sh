#!/usr/bin/env bash
# Build the authors' library from a checkout of their repository and run their program on the
# project's maps: one CSV row per (learner, method, seed), as results/reference/authors_csharp_<map>.csv.
#   tools/authors_csharp/run.sh CHECKOUT MAP SEEDS [JOBS] > authors_csharp_MAP.csv
#   e.g. tools/authors_csharp/run.sh ~/MultiLevelRL test2 10 2
# Needs mono (Debian: mono-mcs mono-devel libgdiplus). Not run by CI.
set -euo pipefail
checkout=$1 map=$2 seeds=$3 jobs=${4:-1}
here=$(cd "$(dirname "$0")" && pwd)
maps=$here/../../predtransfer/envs/grid/maps
build=$(mktemp -d)
src=$checkout/MultiResolutionRL
# the library's files as their project file lists them (MultiResolutionRL.csproj), less the
# three that need the Accord.NET assemblies (LinearFAValue, LinearEgoAlloFAValue, EgoAllo),
# which none of the learners run here uses
mcs -target:library -out:"$build/MRL.dll" -r:System.Drawing.dll -r:System.Windows.Forms.dll \
    -nowarn:0168,0219,0414,0162,0649,0169 \
    "$src"/{Agent,PerformanceStats,RewardMemory,Goal,PathFinder,Policy,StateTree,StateTransition,World}.cs \
    "$src"/ValueCalculation/{ActionValue,ContextSwitchValue,FreireValue,LinearEgoAlloValue,LSValue,ModelBasedValue,ModelFreeValue,MultiResValue,SAStable}.cs \
    > "$build/build.log" 2>&1
mcs -out:"$build/driver.exe" -r:"$build/MRL.dll" -r:System.Drawing.dll "$here/Driver.cs" >> "$build/build.log" 2>&1
echo "learner,method,seed,t_e,cost_of_learning,step_of_minimum,zero_crossing_step,final_cumulative_reward,test_goals,seconds"
# t_e: 1000 as their GUI sets it (Form1.cs:356-359); 1 for model-based prediction, the paper's
for seed in $(seq 0 $((seeds - 1))); do
    for run in "q_learning no_transfer 1000" "q_learning prediction 1000" \
               "model_based no_transfer 1000" "model_based prediction 1"; do
        echo "$run $seed"
    done
done | xargs -P "$jobs" -L 1 sh -c \
    'cd "$0" && MONO_PATH="$0" mono driver.exe "$1"/train.txt "$1"/"$2".txt $3 $4 $6 $5 400000' \
    "$build" "$maps" "$map"
rm -rf "$build"
