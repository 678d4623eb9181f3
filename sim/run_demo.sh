#!/usr/bin/env bash
# make run: the main job on the shipped recorded scan (filled in as the board lands).
set -eu
B=${1:-build}
exec "$B/ridgefit" fit sim/scans/replica_cmm_region.xyz
