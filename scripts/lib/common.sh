# Where things are, for the bash commands of scripts/ (sourced, not run):
#
#   source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
#
# sets
#   voussoir_root        the repository root (absolute)
#   voussoir_build_dir   $BUILD_DIR (a relative one is taken from the repository root), else
#                        <root>/build
#   voussoir_bin         <build dir>/tools/voussoir
#   voussoir_data_dir    the paper authors' data: $VOUSSOIR_DATA_DIR when set and not empty,
#                        else <root>/data/upstream when it exists (scripts/get-data puts it
#                        there), else ../shared/data/upstream beside the repository when it
#                        exists (this workplace's copy), else <root>/data/upstream
#   voussoir_data_hint   what to say when the data is absent
# The Python scripts have the same in scripts/lib/voussoir_scripts.py.

voussoir_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
voussoir_build_dir="${BUILD_DIR:-build}"
[[ "$voussoir_build_dir" == /* ]] || voussoir_build_dir="$voussoir_root/$voussoir_build_dir"
voussoir_bin="$voussoir_build_dir/tools/voussoir"
if [[ -n "${VOUSSOIR_DATA_DIR:-}" ]]; then
  voussoir_data_dir="$VOUSSOIR_DATA_DIR"
elif [[ ! -d "$voussoir_root/data/upstream" && -d "$voussoir_root/../shared/data/upstream" ]]; then
  voussoir_data_dir="$voussoir_root/../shared/data/upstream"
else
  voussoir_data_dir="$voussoir_root/data/upstream"
fi
voussoir_data_hint="the authors' data is absent: run scripts/get-data or set VOUSSOIR_DATA_DIR"
