#!/usr/bin/env bash
# Recording interposes every device-facing HAL function (hal/record/tap.cpp)
# and the replay answers each from the file (hal/replay): a function left out
# would be an input of the firmware that a recording does not keep, and a
# replay would differ without saying why. This check fails when a function
# declared in a tapped header has no HAL_TAP line or no replay, and when a
# header in hal/include/hal is in neither list below (a new HAL interface
# must be classified).
set -euo pipefail
cd "$(dirname "$0")/../.."
# The firmware's inputs and outputs: recorded and replayed.
tapped_headers="clock serial camera console system telemetry_sink files"
# Pure code, or services whose answers change nothing the firmware does or
# says (the log sink; the CPU's vector instructions, whose paths give the
# same results), or recording itself.
untapped_headers="assert panic pnm static_memory status log_sink record recording_format cpu_features"
# Functions of the tapped headers that are not the run's: pure code, and the
# process set-up the host program does before the firmware starts.
exempt="pixel_format_name system_init"

status=0
for header in hal/include/hal/*.hpp; do
    name=$(basename "$header" .hpp)
    case " $tapped_headers $untapped_headers " in
        *" $name "*) ;;
        *) echo "record_tap: $header is not classified: list it in tapped_headers (then tap it in hal/record/tap.cpp" \
                "and answer it in hal/replay/replay_hal.cpp) or in untapped_headers, in $0"
           status=1 ;;
    esac
done

wrapped=" $(sed -n 's/^HAL_TAP.[^"]*"\([^"]*\)".*/\1/p' hal/record/tap.cpp | c++filt \
            | sed -n 's/^hal::\([a-z0-9_]*\)(.*/\1/p' | tr '\n' ' ') "
for name in $tapped_headers; do
    functions=$(grep -E '^[A-Za-z].*[ *&][a-z_][a-z0-9_]*\(' "hal/include/hal/$name.hpp" \
                | sed -E 's/^.*[ *&]([a-z_][a-z0-9_]*)\(.*/\1/')
    for function in $functions; do
        case " $exempt " in *" $function "*) continue ;; esac
        case "$wrapped" in
            *" $function "*) ;;
            *) echo "record_tap: hal::$function (hal/include/hal/$name.hpp) has no HAL_TAP line in hal/record/tap.cpp"
               status=1 ;;
        esac
        if ! grep -qE "^[A-Za-z].*[ *&]$function\(" hal/replay/replay_hal.cpp; then
            echo "record_tap: hal::$function (hal/include/hal/$name.hpp) has no replay in hal/replay/replay_hal.cpp"
            status=1
        fi
    done
done
[ $status -eq 0 ] && echo "record_tap: every device-facing HAL function is recorded and replayed"
exit $status
