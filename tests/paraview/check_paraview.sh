#!/usr/bin/env bash
# The real-client check of the VTK output (make paraview-test): ParaView, as Debian ships it, opens the
# demo's case.pvd at every time step and a mesh.vtu, and reads back exactly cgdem's own values
# (tests/paraview/check_case.py); files in the raw appended layout of before (output.vtk_encoding =
# "appended") are run through the same check, which must fail where ParaView cannot read them.
#   check_paraview.sh BUILD ROOT=APPENDED [ROOT=APPENDED ...]    (as root)
# ROOT: a Debian root with paraview (tests/paraview/paraview_root.sh). APPENDED: what the check must find
# for the appended files in that ParaView: "refused" (ParaView 5.11 on Debian 12's current expat) or
# "opens" (a ParaView whose XML reader turns expat's reparse deferral off). The output is made once and
# opened in every root.
set -euo pipefail
build=$(realpath "$1")
shift
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
work=$build/paraview
cgdem=$build/cgdem
reference=$build/tests/paraview/paraview_reference
demo=$src/cases/demo
end=1.0            # the whole demo (its time.end): 41 snapshots
appended_end=0.05  # three snapshots suffice to show the appended files refused

rm -rf "$work"
mkdir -p "$work"
cp "$here/check_case.py" "$work/"
"$cgdem" run "$demo" --end "$end" --out "$work/inline" --quiet
"$cgdem" mesh "$demo" --out "$work/mesh" > /dev/null
"$reference" "$demo" "$end" "$work/inline.json"
"$cgdem" run "$demo" --end "$appended_end" --set output.vtk_encoding=appended --out "$work/appended" --quiet
"$reference" "$demo" "$appended_end" "$work/appended.json"

# pvpython inside ROOT, the work folder bind-mounted at /mnt/cgdem in a private mount namespace (nothing
# stays mounted when it ends).
pvpython() {
  local root=$1
  shift
  unshare --mount sh -c "mount -t proc proc '$root/proc' && mount -t sysfs sys '$root/sys' && mkdir -p '$root/mnt/cgdem' &&
    mount --bind '$work' '$root/mnt/cgdem' &&
    chroot '$root' env HOME=/tmp LANG=C.UTF-8 pvpython --force-offscreen-rendering /mnt/cgdem/check_case.py $*"
}

for spec in "$@"; do
  root=$(realpath "${spec%=*}") appended=${spec#*=} name=$(basename "${spec%=*}")
  echo "== $name: the demo as cgdem writes it"
  pvpython "$root" /mnt/cgdem/inline /mnt/cgdem/mesh/mesh.vtu /mnt/cgdem/inline.json

  echo "== $name: the demo with output.vtk_encoding = appended (expected: $appended)"
  if pvpython "$root" /mnt/cgdem/appended /mnt/cgdem/mesh/mesh.vtu /mnt/cgdem/appended.json > "$work/appended_$name.log" 2>&1; then
    outcome=opens
  else
    outcome=refused
  fi
  grep -m3 -E "ERR|FAIL|failures|read everything" "$work/appended_$name.log" || true
  if [ "$outcome" != "$appended" ]; then
    echo "check_paraview.sh: ParaView in $root $outcome the appended files, expected: $appended" >&2
    cat "$work/appended_$name.log" >&2
    exit 1
  fi
  echo "ok: ParaView in $name reads cgdem's output exactly; the appended layout: $outcome, as expected"
done
