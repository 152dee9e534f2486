#!/usr/bin/env bash
# Malformed cases end with exit code 1, one error line naming the file (and key), and nothing overwritten.
#   badInput.sh SOURCE_ROOT WORK_DIR
set -uo pipefail
root="$1"; work="$2"
. "$root/etc/bashrc"
fails=0
mkdir -p "$work"
base="$work/badInputBase"
rm -rf "$base"; cp -r "$root/caseTemplates/damBreak2D" "$base"
mmpsDictionary -case "$base" system/generateDict -entry spacing -set 0.0146 >/dev/null
mmpsGenerate -case "$base" > /dev/null || { echo "FAIL: base case does not generate"; exit 1; }

# expect APP NAME FILE EDIT_ENTRY VALUE EXPECTED_TEXT: sets one entry (or replaces the file when ENTRY is '-')
expect() {
  local app="$1" name="$2" file="$3" entry="$4" value="$5" text="$6"
  local c="$work/bad_$name"
  rm -rf "$c"; cp -r "$base" "$c"
  if [ "$entry" = "-" ]; then printf '%b' "$value" > "$c/$file"; else
    mmpsDictionary -case "$c" "$file" -entry "$entry" -set "$value" > /dev/null 2>&1 || { printf '%b\n' "$value" >> "$c/$file"; }
  fi
  local before; before=$(md5sum "$c/0/particles.vtu")
  "$app" -case "$c" > "$c/stdout" 2> "$c/stderr"; local rc=$?
  local lines; lines=$(grep -c . "$c/stderr")
  if [ $rc -ne 1 ] || [ "$lines" -ne 1 ] || ! grep -qF "$file" "$c/stderr" || ! grep -qF "$text" "$c/stderr" \
     || [ "$before" != "$(md5sum "$c/0/particles.vtu")" ]; then
    echo "FAIL $name: rc=$rc, stderr: $(cat "$c/stderr")"; fails=$((fails + 1))
  else
    echo "ok   $name: $(cat "$c/stderr")"
  fi
}
# expect_case APP NAME FILE EXPECTED_TEXT SETUP: runs SETUP (shell, in the copied case) instead of an entry edit
expect_case() {
  local app="$1" name="$2" file="$3" text="$4" setup="$5"
  local c="$work/bad_$name"
  rm -rf "$c"; cp -r "$base" "$c"
  ( cd "$c" && eval "$setup" ) > /dev/null 2>&1
  local before; before=$(cd "$c" && find . -type f ! -name 'std*' -exec md5sum {} + | sort)
  "$app" -case "$c" > "$c/stdout" 2> "$c/stderr"; local rc=$?
  local lines; lines=$(grep -c . "$c/stderr")
  if [ $rc -ne 1 ] || [ "$lines" -ne 1 ] || ! grep -qF "$file" "$c/stderr" || ! grep -qF "$text" "$c/stderr" \
     || [ "$before" != "$(cd "$c" && find . -type f ! -name 'std*' -exec md5sum {} + | sort)" ]; then
    echo "FAIL $name: rc=$rc, stderr: $(cat "$c/stderr")"; fails=$((fails + 1))
  else
    echo "ok   $name: $(cat "$c/stderr")"
  fi
}

expect mmpsSolver yamlSyntax system/controlDict - 'endTime: [0.4\ndeltaT: 1e-3\nwriteInterval: 0.1\n' "YAML syntax error"
expect mmpsSolver unknownKey system/controlDict - 'endTime: 0.4\ndeltaT: 1e-3\nwriteIntervall: 0.1\n' "did you mean 'writeInterval'"
expect mmpsSolver wrongType system/controlDict endTime soon "expected a number"
expect mmpsSolver duplicateKey system/controlDict - 'endTime: 0.4\ndeltaT: 1e-3\nwriteInterval: 0.1\nendTime: 1\n' "key 'endTime' (line 4): the key is written twice"
expect mmpsSolver duplicateNestedKey system/mpsSchemes - 'collision:\n  enabled: true\n  alpha: 0.85\n  enabled: false\n' "key 'collision.enabled' (line 4)"
expect mmpsSolver missingKey system/controlDict - 'endTime: 0.4\nwriteInterval: 0.1\n' "key 'deltaT'"
expect mmpsSolver negativeEndTime system/controlDict endTime -1 "expected a number >= 0"
expect mmpsSolver zeroWriteInterval system/controlDict writeInterval 0 "expected a number > 0"
expect mmpsSolver zeroSpacing system/generateDict spacing 0 "expected a number > 0"
expect mmpsSolver negativeDensity constant/physicalProperties phases/water/rho -1000 "key 'phases.water.rho'"
expect mmpsSolver negativeViscosity constant/physicalProperties phases/water/mu -1 "key 'phases.water.mu'"
expect mmpsSolver gravityDimension constant/physicalProperties gravity '[0, -9.81, 0]' "expected 2 components"
expect mmpsGenerate regionOutside system/generateDict regions/0/max '[0.7, 0.292]' "outside the domain"
expect mmpsGenerate noFluid system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.1, 0.1], empty: true}\n' "no fluid particles"
expect mmpsGenerate unresolvedRegion system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.146, 0.292], phase: water}\n  - {type: circle, centre: [0.3, 0.1], radius: 0.002, phase: water}\n' "too coarse"
expect mmpsSolver missingFile system/mpsSolution - 'pressure: {solver: LU}\n' "expected one of CG, CHOLMOD"
expect mmpsSolver soundSpeedUnknownPhase system/mpsSchemes compressibility '{soundSpeed: {air: 340}}' "unknown phase 'air'"
expect mmpsSolver soundSpeedNotCompressible system/mpsSchemes compressibility '{soundSpeed: {water: 1500}}' "is not compressible"
expect mmpsSolver smoothingRadiusRange system/mpsSchemes surfaceTension '{smoothingRadius: 9}' "between 1.5 and 6"
expect mmpsSolver repulsionRange system/mpsSchemes surfaceTension '{repulsion: 2}' "expected a coefficient between 0 and 1"
expect mmpsSolver negativeRepulsion system/mpsSchemes surfaceTension '{repulsion: -0.1}' "key 'surfaceTension.repulsion'"
expect mmpsSolver unknownSurfaceTensionModel system/mpsSchemes surfaceTension "{model: potential}" "expected one of csf, pressureJump"
# controlDict: ranges and contradictory settings
expect mmpsSolver maxCourantRange system/controlDict maxCourant 2 "expected a number in (0, 1]"
expect mmpsSolver maxDiffusionRange system/controlDict maxDiffusion 0.9 "expected a number in (0, 0.5]"
expect mmpsSolver maxCapillaryRange system/controlDict maxCapillary 1.5 "expected a number in (0, 1]"
expect mmpsSolver negativeThreads system/controlDict threads -1 "key 'threads'"
expect mmpsSolver unknownBackend system/controlDict backend gpu "key 'backend'"
expect mmpsSolver deltaTOverEndTime system/controlDict deltaT 5 "deltaT is larger than endTime"
expect mmpsSolver zeroLogInterval system/controlDict logInterval 0 "key 'logInterval'"
expect mmpsSolver startTimeWithoutKey system/controlDict startFrom startTime "needs the key 'startTime'"
expect mmpsSolver startTimeContradiction system/controlDict startTime 0.5 "only read with startFrom: startTime"
expect_case mmpsSolver startTimeMissingDir system/controlDict "no time directory 0.7" 'printf "startFrom: startTime\nstartTime: 0.7\n" >> system/controlDict'
expect mmpsSolver unknownStopAt system/controlDict stopAt later "key 'stopAt'"
expect mmpsSolver maxSpeedRatioRange system/controlDict maxSpeedRatio 0.5 "expected 0 (no speed guard)"
expect mmpsSolver functionUnknownType system/controlDict functions '{f: {type: forces, interval: 0.1}}' "key 'functions.f.type'"
expect mmpsSolver functionNoInterval system/controlDict functions '{f: {type: bubbles}}' "key 'functions.f.interval'"
expect mmpsSolver functionUnknownPhase system/controlDict functions '{f: {type: bubbles, interval: 0.1, phase: oil}}' "unknown phase 'oil'"
expect mmpsSolver probesDimension system/controlDict functions '{p: {type: probes, interval: 0.1, points: [[0.1, 0.1, 0.1]]}}' "point 0 has 3 coordinates; the case is 2D"
expect mmpsSolver probesOutside system/controlDict functions '{p: {type: probes, interval: 0.1, points: [[5, 0.1]]}}' "every point lies outside the domain"
# mpsSolution and mpsSchemes
expect mmpsSolver toleranceRange system/mpsSolution pressure/tolerance 2 "expected a relative tolerance < 1"
expect mmpsSolver zeroMaxIter system/mpsSolution pressure/maxIter 0 "expected a positive number of iterations"
expect mmpsSolver unknownPreconditioner system/mpsSolution pressure/preconditioner AMG "key 'pressure.preconditioner'"
expect mmpsSolver unknownOrdering system/mpsSolution - 'pressure: {ordering: RCM}\n' "key 'pressure.ordering'"
expect mmpsSolver orderingWithoutFactor system/mpsSolution - 'pressure: {preconditioner: diagonal, ordering: AMD}\n' "applies to the incompleteCholesky preconditioner"
expect mmpsSolver negativeGamma system/mpsSchemes gamma -0.1 "key 'gamma'"
expect mmpsSolver gammaAndRelaxationTime system/mpsSchemes - 'gamma: 0.01\ndensityRelaxationTime: 0.1\n' "either gamma or densityRelaxationTime, not both"
expect mmpsSolver zeroRadius system/mpsSchemes reGradient 0 "key 'reGradient'"
expect mmpsSolver collisionNotBool system/mpsSchemes collision/enabled perhaps "key 'collision.enabled'"
expect mmpsSolver pressurePredictorNotBool system/mpsSchemes viscosity "viscosity: {scheme: implicit, pressurePredictor: sometimes}" "key 'viscosity.pressurePredictor'"
expect mmpsSolver shiftingCapTooLarge system/mpsSchemes particleShifting "particleShifting: {enabled: true, maxShift: 2}" "expected a number in (0, 0.5]"
expect mmpsGenerate jitterTooLarge system/generateDict jitter 0.5 "key 'jitter'"
expect mmpsSolver negativeAcousticDamping system/mpsSchemes compressibility "compressibility: {acousticDamping: -1}" "key 'compressibility.acousticDamping'"
expect mmpsSolver unknownRestState system/mpsSchemes compressibility "compressibility: {restState: relaxed}" "key 'compressibility.restState'"
# a restart with restState: equilibrium from a time written without it (the rest state cannot be rebuilt there)
expect_case mmpsSolver restartWithoutRestPressure particles.vtu "point array is missing" \
  'sed -i "s/mu: 1.0e-3}/mu: 1.0e-3, compressible: true}/" constant/physicalProperties && mmpsDictionary -case . system/controlDict -entry endTime -set 0.002 && mmpsDictionary -case . system/controlDict -entry writeInterval -set 0.001 && mmpsSolver -case . && printf "compressibility: {restState: equilibrium}\n" >> system/mpsSchemes && mmpsDictionary -case . system/controlDict -entry endTime -set 0.004 && printf "startFrom: latestTime\n" >> system/controlDict'
# physicalProperties
expect mmpsSolver noPhases constant/physicalProperties - 'gravity: [0, -9.81]\nphases: {}\n' "key 'phases'"
expect mmpsSolver phaseWithoutRho constant/physicalProperties - 'gravity: [0, -9.81]\nphases:\n  water: {mu: 1.0e-3}\n' "key 'phases.water.rho'"
expect mmpsSolver compressibleNotBool constant/physicalProperties - 'gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3, compressible: maybe}\n' "key 'phases.water.compressible'"
expect mmpsSolver sigmaUnknownPhase constant/physicalProperties - 'gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\nsurfaceTension:\n  - {between: [water, oil], sigma: 0.07}\n' "oil"
expect mmpsSolver negativeSigma constant/physicalProperties - 'gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\n  air: {rho: 1, mu: 1.0e-5}\nsurfaceTension:\n  - {between: [water, air], sigma: -1}\n' "surfaceTension"
# generateDict: geometry
expect mmpsGenerate domainInverted system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [-0.5, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.146, 0.292], phase: water}\n' "key 'domain"
expect mmpsGenerate domainDimensions system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365, 0.1]}\nregions:\n  - {type: box, min: [0, 0], max: [0.146, 0.292], phase: water}\n' "key 'domain"
expect mmpsGenerate unknownRegionType system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: triangle, min: [0, 0], max: [0.1, 0.1], phase: water}\n' "key 'regions[0].type'"
expect mmpsGenerate regionUnknownPhase system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.1, 0.1], phase: oil}\n' "oil"
expect mmpsGenerate negativeRadius system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: circle, centre: [0.2, 0.2], radius: -0.1, phase: water}\n' "radius"
expect mmpsGenerate unknownBoundary system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nboundary: {xMin: slippery, xMax: noSlip, yMin: noSlip, yMax: noSlip}\nregions:\n  - {type: box, min: [0, 0], max: [0.146, 0.292], phase: water}\n' "key 'boundary.xMin'"
expect mmpsGenerate regionVelocityDimension system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.1, 0.1], phase: water, velocity: [1, 0, 0]}\n' "velocity"
expect mmpsGenerate taylorGreenNegativeCell system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.1, 0.1], phase: water, taylorGreen: {amplitude: 1, cell: -0.1}}\n' "key 'regions[0].taylorGreen.cell'"
expect mmpsGenerate taylorGreenInCircle system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: circle, centre: [0.2, 0.2], radius: 0.1, phase: water, taylorGreen: {amplitude: 1}}\n' "taylorGreen"
# particle files and time directories
expect_case mmpsSolver truncatedVtu 0/particles.vtu "truncated or corrupt" 'head -c 3000 0/particles.vtu > x && mv x 0/particles.vtu'
expect_case mmpsSolver garbageVtu 0/particles.vtu "truncated or corrupt" 'echo "not xml at all" > 0/particles.vtu'
expect_case mmpsSolver vtuArrayLength 0/particles.vtu "shorter than NumberOfPoints" 'python3 -c "
import meshio, re
m = meshio.read(\"0/particles.vtu\"); meshio.write(\"a.vtu\", m, binary=False)
t = open(\"a.vtu\").read()
t = re.sub(r\"(Name=.pressure.[^>]*>\s*)(\S+\s+)\", r\"\1\", t, count=1)
open(\"0/particles.vtu\", \"w\").write(t)" && rm a.vtu'
expect_case mmpsSolver noTimeDirectory 0/particles.vtu "run mmpsGenerate first" 'rm -rf 0'
expect_case mmpsSolver corruptRunState uniform/time "corrupt run state" 'mkdir -p 0/uniform && printf "time: [oops\n" > 0/uniform/time && printf "startFrom: latestTime\n" >> system/controlDict'
expect_case mmpsSolver phaseIndexOutOfRange 0/particles.vtu "phases" 'python3 -c "
import meshio, numpy as np
m = meshio.read(\"0/particles.vtu\"); m.point_data[\"phase\"] = np.where(m.point_data[\"kind\"] == 0, 3, m.point_data[\"phase\"]).astype(np.int32)
meshio.write(\"0/particles.vtu\", m)"'
# particles that do not belong to the dictionaries (edited after mmpsGenerate), or a corrupt state in them
expect_case mmpsSolver spacingAfterGenerate 0/particles.vtu "generated with spacing 0.0146" 'mmpsDictionary -case . system/generateDict -entry spacing -set 0.01'
expect_case mmpsSolver domainAfterGenerate 0/particles.vtu "generated in the domain" 'mmpsDictionary -case . system/generateDict -entry domain/max -set "[1.0, 0.365]"'
expect_case mmpsSolver phaseRenamedAfterGenerate 0/particles.vtu "generated with the phases [water]" 'sed -i "s/water:/fluid:/" constant/physicalProperties && sed -i "s/phase: water/phase: fluid/" system/generateDict'
expect_case mmpsSolver wallLayersAfterGenerate 0/particles.vtu "wall layers" 'printf "reGradient: 4.1\n" >> system/mpsSchemes && sed -i "0,/^reGradient:/{/^reGradient:/d}" system/mpsSchemes'
for what in position:points velocity pressure outside:points duplicateId:id; do
  field="${what#*:}"; what="${what%%:*}"
  expect_case mmpsSolver "particle_$what" 0/particles.vtu "particle id" 'python3 -c "
import meshio, numpy as np
m = meshio.read(\"0/particles.vtu\"); i = int(np.flatnonzero(m.point_data[\"kind\"] == 0)[3])
w = \"'"$what"'\"
if w == \"position\": m.points[i, 0] = np.nan
if w == \"velocity\": m.point_data[\"velocity\"][i, 1] = np.nan
if w == \"pressure\": m.point_data[\"pressure\"][i] = np.inf
if w == \"outside\": m.points[i, 0] = 50.0
if w == \"duplicateId\": m.point_data[\"id\"][i] = m.point_data[\"id\"][i + 1]
meshio.write(\"0/particles.vtu\", m)"'
done
expect_case mmpsSolver initialGuessViscosity system/mpsSolution "applies to the pressure block" 'mmpsDictionary -case . system/mpsSchemes -entry viscosity/scheme -set implicit && printf "viscosity: {initialGuess: extrapolated}\n" >> system/mpsSolution'
# the viscosity block is checked with the explicit scheme too (the base case's), not first when implicit is chosen
expect_case mmpsSolver viscosityBlockTypo system/mpsSolution "key 'viscosity.tolerence'" 'printf "viscosity: {tolerence: 1e-8}\n" >> system/mpsSolution'
expect mmpsGenerate polygonTwoPoints system/generateDict - 'spacing: 0.02\ndomain: {min: [0, 0], max: [0.4, 0.3]}\nregions:\n  - {type: polygon, vertices: [[0, 0], [0.1, 0]], phase: water}\n' "at least 3 points"
expect mmpsGenerate polygonBowTie system/generateDict - 'spacing: 0.02\ndomain: {min: [0, 0], max: [0.4, 0.3]}\nregions:\n  - {type: polygon, vertices: [[0, 0], [0.2, 0.2], [0.2, 0], [0, 0.2]], phase: water}\n' "vertex 0 to 1 crosses the edge from vertex 2 to 3"
expect mmpsGenerate ellipsoidIn2D system/generateDict - 'spacing: 0.02\ndomain: {min: [0, 0], max: [0.4, 0.3]}\nregions:\n  - {type: ellipsoid, centre: [0.1, 0.1], semiAxes: [0.05, 0.02], phase: water}\n' "an ellipsoid is 3D"
expect mmpsGenerate spacingTooFine system/generateDict spacing 2e-5 "use a coarser spacing"
expect mmpsSolver sigmaPairTwice constant/physicalProperties - 'gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\n  air: {rho: 1, mu: 1.0e-5}\nsurfaceTension:\n  - {between: [water, air], sigma: 0.07}\n  - {between: [air, water], sigma: 0.05}\n' "give each pair once"
# expect_allrun NAME TEXT SETUP: a template's Allrun on a case that SETUP (shell, in the copied case) breaks stops
# with TEXT on stderr before it removes any result (a time directory and validation.csv stand for them)
expect_allrun() {
  local name="$1" text="$2" setup="$3"
  local c="$work/bad_allrun_$name"
  rm -rf "$c"; cp -r "$base" "$c"; mkdir -p "$c/0.5" "$c/postProcessing"; touch "$c/0.5/result" "$c/postProcessing/validation.csv"
  ( cd "$c" && eval "$setup" ) > /dev/null 2>&1
  if (cd "$c" && MMPS_ROOT="$root" ./Allrun > stdout 2> stderr); then
    echo "FAIL allrun_$name: Allrun succeeded"; fails=$((fails + 1))
  elif [ -f "$c/0.5/result" ] && [ -f "$c/postProcessing/validation.csv" ] && grep -qF "$text" "$c/stderr"; then
    echo "ok   allrun_$name: $(tr '\n' ' ' < "$c/stderr")"
  else
    echo "FAIL allrun_$name: results removed or no message: $(cat "$c/stderr")"; fails=$((fails + 1))
  fi
}
# a misspelt key, and dictionaries that read well but make a scene that cannot run: the generator's checks (a region
# the spacing does not resolve) and the solver's (an incompressible fluid filling the closed box) run in
# mmpsSolver -checkDictionaries too, before cleanCase
expect_allrun typo "did you mean 'spacing'" "sed -i 's/^spacing:/spacng:/' system/generateDict"
expect_allrun unresolvedRegion "too coarse" \
  "printf 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.146, 0.292], phase: water}\n  - {type: circle, centre: [0.3, 0.1], radius: 0.002, phase: water}\n' > system/generateDict"
expect_allrun closedBox "fills the closed box" "mmpsDictionary system/generateDict -entry regions/0/max -set '[0.584, 0.365]'"
# fuzzing findings (tests/fuzz): an unknown DataArray type crashed VTK's reader; a NUL byte split the message
expect_case mmpsSolver vtuUnknownType 0/particles.vtu "unknown type 'Float45'" 'sed -i "s/type=\"Float64\" Name=\"TimeValue\"/type=\"Float45\" Name=\"TimeValue\"/" 0/particles.vtu'
expect mmpsSolver controlCharacter constant/physicalProperties - 'gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\0377\0000\n' "YAML syntax error"
expect_case mmpsSolver vtuHeaderType 0/particles.vtu "corrupt compression header" 'sed -i "s/header_type=\"UInt64\"/headerWtype=\"UInt64\"/" 0/particles.vtu'
expect_case mmpsSolver vtuEmptyTime 0/particles.vtu "TimeValue" 'sed -i "s/Name=\"TimeValue\" NumberOfTuples=\"1\"/Name=\"TimeValue\" NumberOfTuples=\"0\"/" 0/particles.vtu'
expect mmpsSolver complexKey system/mpsSchemes - 'reGradient: 2.1\ncollision:\n  enabled: true\n? alpha: 0\n  epsilon: 0.2\n' "a key must be a plain name"
# a stopAt: writeNow left from stopping a run would stop the next before its first step: refused, nothing changed
expect_case mmpsSolver stopAtWriteNow system/controlDict "set stopAt: endTime to run" 'mmpsDictionary -case . system/controlDict -entry stopAt -set writeNow'
# a post-processing utility on particles generated with another phase list (it read their phase indices out of
# bounds); mmpsDictionary adds the new phase after the others, so the indices of the listed ones stay
expect_case mmpsEnergy phaseAdded 0/particles.vtu "generated with the phases [water]" "mmpsDictionary -case . constant/physicalProperties -entry phases/oil -set '{rho: 800, mu: 0.01}'"
order=$(grep -nE '^ +(water|oil):' "$work/bad_phaseAdded/constant/physicalProperties" | cut -d: -f2 | tr -d ' \n')
[ "$order" = "wateroil" ] && echo "ok   dictionarySetOrder: a new phase goes after the others" ||
  { echo "FAIL dictionarySetOrder: mmpsDictionary -set put the phases in the order $order"; fails=$((fails + 1)); }
echo "$fails failures"
[ $fails -eq 0 ]
