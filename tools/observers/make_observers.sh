#!/bin/sh
# Tabulates the CIE standard observers that Argyll CMS compiles in (Debian
# package `argyll`, spec2cie 2.3.1) as prism spectra CSVs on the 1 nm grid,
# 360-830 nm: uplift/data/observers/<name>.csv, header wavelength_nm,x,y,z.
#
# Method: 471 unit impulses (reflectance 1 at one wavelength, 0 elsewhere)
# under an equal-energy illuminant; spec2cie's XYZ of the impulse at λ is
# x̄(λ) / Σȳ (its own normalisation, perfect white Y = 1), so each table is
# rescaled to a peak ȳ of 1 (the CIE's convention). The CIE 1931 table
# prism has always used (uplift/data/cie1931_2deg_xyz_cmf.csv) stays the
# default; this script's 1931 output reproduces it to 6 digits (the check
# at the end prints the largest difference).
#
# Usage: tools/observers/make_observers.sh   (needs spec2cie and python3)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/uplift/data/observers"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
python3 "$root/tools/observers/impulses.py" "$work"
for pair in 1964_10:cie1964-10 2012_2:cie2006-2 2012_10:cie2006-10 1931_2:argyll-cie1931-2; do
  argyll=${pair%%:*}
  name=${pair#*:}
  spec2cie -n -i "$work/E.sp" -o "$argyll" "$work/impulses.ti3" "$work/$name.ti3"
  python3 "$root/tools/observers/impulses.py" "$work" "$work/$name.ti3" "$out/$name.csv" "spec2cie -o $argyll (Argyll CMS $(spec2cie 2>&1 | sed -n 's/.*Version \([0-9.]*\).*/\1/p' | head -1))"
done
# The 1931 check, then the 1931 table itself is not kept (prism's own is).
python3 "$root/tools/observers/impulses.py" --compare "$out/argyll-cie1931-2.csv" "$root/uplift/data/cie1931_2deg_xyz_cmf.csv"
rm "$out/argyll-cie1931-2.csv"
