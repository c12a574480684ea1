# Sourced by the benchmark scripts that run toulbar2 on an exported network.
# toulbar2_verdict TENON PROBLEM NETWORK NAME OUT FLAGS...: sets `optimum` to the optimum toulbar2
# printed in OUT/NAME.toulbar2.log (empty when it proved none: toulbar2 exits 0 whatever happens)
# and `valid` to yes when its solution, OUT/NAME.sol, imports into a plan that `tenon validate`
# accepts at the export's resolution flags, else no.
toulbar2_verdict() {
  local tenon=$1 problem=$2 network=$3 name=$4 out=$5
  shift 5
  optimum=$(sed -n 's/^Optimum: \([0-9]*\).*/\1/p' "$out/$name.toulbar2.log")
  valid=no
  if [ -s "$out/$name.sol" ] &&
     "$tenon" import-solution "$problem" "$out/$name.sol" --map "$network.map.json" \
       --out "$out/$name.plan.json" 2> /dev/null &&
     "$tenon" validate "$problem" "$out/$name.plan.json" "$@" > /dev/null 2>&1; then
    valid=yes
  fi
}
