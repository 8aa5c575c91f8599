#!/usr/bin/env bash
# Opens undex .vtp output with Debian 12's own ParaView (pvpython), to check
# that the files are readable by the ParaView a Debian user gets.
#
# Debian's paraview packages conflict with libvtk9-dev (which undex builds
# against), so ParaView lives in a throw-away Debian root built once with
# debootstrap. Run as root.
#
# Usage: scripts/paraview_check.sh <output/case folder>
#        scripts/paraview_check.sh --setup     (only build the Debian root)
# Env:   PV_ROOT   where the Debian root lives (default /tmp/pv-root)
#
# For the folder it prints the ParaView, VTK and expat versions, then for
# particles.pvd (at its last time step), for the last .vtp on its own and (an
# MPI run) for the last .pvtp the number of points and the range of
# pressure_Pa, or the reader's error.
# Exit status 0 when both read, 1 when either fails, 2 on wrong use.
# shellcheck disable=SC2016  # the dpkg-query formats are meant literally
set -euo pipefail

PV_ROOT=${PV_ROOT:-/tmp/pv-root}
SOURCES=/etc/apt/sources.list.d/debian.sources

if [[ $# -ne 1 ]]; then
  echo "usage: $0 <output/case folder> | --setup" >&2
  exit 2
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "$0: run as root (debootstrap, chroot and mount need it)" >&2
  exit 2
fi

proc_mounted() { mountpoint -q "$PV_ROOT/proc"; }

cleanup() {
  if proc_mounted; then umount "$PV_ROOT/proc"; fi
}
trap cleanup EXIT

setup_root() {
  if [[ -x "$PV_ROOT/usr/bin/pvpython" ]]; then
    return
  fi
  if ! command -v debootstrap >/dev/null; then
    apt-get install -y debootstrap
  fi
  local mirror
  mirror=$(awk '/^URIs:/ {print $2; exit}' "$SOURCES")
  if [[ ! -x "$PV_ROOT/usr/bin/apt-get" ]]; then
    debootstrap --variant=minbase bookworm "$PV_ROOT" "$mirror"
  fi
  rm -f "$PV_ROOT/etc/apt/sources.list"
  cp "$SOURCES" "$PV_ROOT/etc/apt/sources.list.d/"
  # The host's apt settings (e.g. for a snapshot mirror) apply inside too.
  cp /etc/apt/apt.conf.d/* "$PV_ROOT/etc/apt/apt.conf.d/" 2>/dev/null || true
  proc_mounted || mount --bind /proc "$PV_ROOT/proc"
  chroot "$PV_ROOT" /usr/bin/env DEBIAN_FRONTEND=noninteractive \
    bash -c 'apt-get update && apt-get install -y --no-install-recommends python3-paraview'
}

setup_root
if [[ $1 == --setup ]]; then
  exit 0
fi

folder=${1%/}
if [[ ! -f "$folder/particles.pvd" || ! -d "$folder/vtp" ]]; then
  echo "$0: $folder has no particles.pvd and vtp/ (an undex output/<case> folder)" >&2
  exit 2
fi

work="$PV_ROOT/tmp/pvcheck"
rm -rf "$work"
mkdir -p "$work"
cp "$folder/particles.pvd" "$work/"
cp -r "$folder/vtp" "$work/vtp"

cat >"$work/check.py" <<'EOF'
import glob, os, sys
from paraview.simple import *
from paraview import servermanager
from vtkmodules.vtkCommonCore import vtkVersion

print("ParaView:", servermanager.vtkSMProxyManager.GetParaViewSourceVersion())
print("VTK:", vtkVersion.GetVTKVersion())
ok = True

def report(label, reader, time=None):
    global ok
    if time is not None:
        reader.UpdatePipeline(time)
    else:
        reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    n = data.GetNumberOfPoints() if data is not None else 0
    arr = data.GetPointData().GetArray("pressure_Pa") if n else None
    if n and arr is not None:
        lo, hi = arr.GetRange()
        print(f"{label}: OK, {n} points, pressure_Pa range [{lo:.6g}, {hi:.6g}]")
    else:
        print(f"{label}: FAILED, {n} points, pressure_Pa {'missing' if arr is None else 'present'}")
        ok = False

pvd = PVDReader(FileName="/tmp/pvcheck/particles.pvd")
times = list(pvd.TimestepValues) if pvd.TimestepValues else []
late = times[-1] if times else None
print(f"particles.pvd: {len(times)} time steps")
report(f"particles.pvd at t = {late}", pvd, late)

vtps = sorted(glob.glob("/tmp/pvcheck/vtp/*.vtp"))
one = XMLPolyDataReader(FileName=[vtps[-1]])
report(os.path.basename(vtps[-1]), one)
# An MPI run's outputs: one .pvtp each (ParaView's parallel PolyData), a .vtp piece per rank.
pvtps = sorted(glob.glob("/tmp/pvcheck/vtp/*.pvtp"))
if pvtps:
    report(os.path.basename(pvtps[-1]), OpenDataFile(pvtps[-1]))
sys.exit(0 if ok else 1)
EOF

proc_mounted || mount --bind /proc "$PV_ROOT/proc"
chroot "$PV_ROOT" dpkg-query -W -f='${Package} ${Version}\n' \
  libexpat1 python3-paraview paraview 2>/dev/null || true
expat=$(chroot "$PV_ROOT" dpkg-query -W -f='${Version}' libexpat1)
if ! dpkg --compare-versions "$expat" ge 2.5.0-1+deb12u2; then
  echo "note: libexpat1 $expat predates the reparse deferral (2.5.0-1+deb12u2): appended" \
    ".vtp would read here although they fail with a current Debian 12" >&2
fi
# pvpython prints reader errors on stderr; fold them in so they are seen.
chroot "$PV_ROOT" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/tmp \
  pvpython --force-offscreen-rendering /tmp/pvcheck/check.py 2>&1
