# Shared steps of the make_*.sh scripts (bash): run an OpenFOAM tutorial and keep only what
# ParaView's OpenFOAM reader needs to show its final state. Sourced, not run.

TUTORIALS=${TUTORIALS:-/usr/share/doc/openfoam-examples/examples/compressible/rhoCentralFoam}

# Debian's OpenFOAM 1912 finds its etc/ files only through this environment.
foam_env() {
    local bashrc=${FOAM_BASHRC:-/usr/share/openfoam/etc/bashrc}
    [ -r "$bashrc" ] || { echo "no OpenFOAM environment at $bashrc (set FOAM_BASHRC)" >&2; exit 1; }
    # Its own noise (a missing foamCleanPath) is harmless; keep it off the terminal.
    set +u
    . "$bashrc" >/dev/null 2>&1 || true
    command -v blockMesh >/dev/null || { echo "blockMesh not found after sourcing $bashrc" >&2; exit 1; }
}

# foam_copy TUTORIAL DIR: a writable copy of a tutorial, with gzipped files unpacked.
foam_copy() {
    cp -r "$TUTORIALS/$1" "$2"
    chmod -R u+w "$2"
    find "$2" -name '*.gz' -exec gunzip -f {} +
}

# foam_set DICT KEY VALUE
foam_set() {
    foamDictionary -entry "$2" -set "$3" "$1" >/dev/null
}

# foam_run DIR APP [ARGS]: runs APP in DIR, its output in DIR/log.APP; fails loudly.
foam_run() {
    local dir=$1 app=$2
    shift 2
    if ! (cd "$dir" && "$app" "$@" >"log.$app" 2>&1); then
        tail -20 "$dir/log.$app" >&2
        echo "$app failed in $dir" >&2
        exit 1
    fi
}

# foam_export DIR TIME OUT: the mesh, the thermophysical constants, controlDict, the
# volume fields of time TIME and an empty OUT/<name>.foam for the reader.
foam_export() {
    local dir=$1 time=$2 out=$3 f
    [ -d "$dir/$time" ] || { echo "no time directory $time in $dir" >&2; exit 1; }
    rm -rf "$out"
    mkdir -p "$out/constant/polyMesh" "$out/system" "$out/$time"
    for f in boundary faces neighbour owner points; do
        cp "$dir/constant/polyMesh/$f" "$out/constant/polyMesh/"
    done
    cp "$dir/constant/thermophysicalProperties" "$out/constant/"
    cp "$dir/system/controlDict" "$out/system/"
    for f in p T U rho; do
        [ -f "$dir/$time/$f" ] || { echo "field $f not written at time $time" >&2; exit 1; }
        cp "$dir/$time/$f" "$out/$time/"
    done
    : >"$out/$(basename "$out").foam"
}
