#!/usr/bin/env bash
# Inspect swarmbuild's LCM traffic with the stock lcm-spy, which shows every channel decoded.
# The stock `lcm-spy` launcher fails on Java 17 (it passes -Xincgc) and knows none of our
# types: this script builds the Java types from lcmtypes/*.lcm (lcm-gen -j, javac) and starts
# lcm.spy.Spy with them on the class path.
#
#   scripts/lcm_spy.sh [--lcm-url URL]   start lcm-spy (needs a display) on URL
#                                        (default: udpm://239.255.76.67:7667?ttl=0)
#   scripts/lcm_spy.sh --check [LOG]     build the types, check that lcm-spy starts, and if LOG
#                                        is given decode every swarmbuild event of it in Java
#
# To look at a recorded run: start this script, then play the log onto the same bus:
#   lcm-logplayer --speed 10 --lcm-url 'udpm://239.255.76.67:7667?ttl=0' out/hand/events.lcm
# Needs: java and javac (Debian: default-jdk-headless), lcm.jar (Debian: liblcm-java), lcm-gen
# (liblcm-bin). Optional: jchart2d.jar (libjchart2d-java) for lcm-spy's charts.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
url="udpm://239.255.76.67:7667?ttl=0"
check=0
log=""
while [ $# -gt 0 ]; do
  case "$1" in
    --lcm-url) url=${2:?--lcm-url needs a URL}; shift 2 ;;
    --check) check=1; shift; if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then log=$1; shift; fi ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lcm_spy.sh: unknown argument \"$1\" (see --help)" >&2; exit 2 ;;
  esac
done

lcm_jar=${LCM_JAR:-/usr/share/java/lcm.jar}
missing=()
command -v java >/dev/null || missing+=("java (apt-get install default-jdk-headless)")
command -v javac >/dev/null || missing+=("javac (apt-get install default-jdk-headless)")
command -v jar >/dev/null || missing+=("jar (apt-get install default-jdk-headless)")
command -v lcm-gen >/dev/null || missing+=("lcm-gen (apt-get install liblcm-bin)")
[ -f "$lcm_jar" ] || missing+=("$lcm_jar (apt-get install liblcm-java, or set LCM_JAR)")
if [ ${#missing[@]} -gt 0 ]; then
  echo "lcm_spy.sh: cannot run lcm-spy, missing:" >&2
  for m in "${missing[@]}"; do echo "  - $m" >&2; done
  exit 1
fi
if [ -n "$log" ] && [ ! -f "$log" ]; then
  echo "lcm_spy.sh: $log: no such event log" >&2
  exit 2
fi

# The Java types, rebuilt when a .lcm file is newer than the jar.
work=${SWARMBUILD_SPY_DIR:-$root/build-spy}
types_jar=$work/swarmbuild_lcmtypes.jar
if [ ! -f "$types_jar" ] || [ -n "$(find "$root/lcmtypes" -name '*.lcm' -newer "$types_jar")" ]; then
  rm -rf "$work/java" "$work/classes"
  mkdir -p "$work/java" "$work/classes"
  lcm-gen -j --jpath "$work/java" "$root"/lcmtypes/*.lcm
  javac -nowarn -cp "$lcm_jar" -d "$work/classes" "$work"/java/swarmbuild_v1/*.java
  jar cf "$types_jar" -C "$work/classes" .
fi
classpath=$lcm_jar:$types_jar
chart_jar=/usr/share/java/jchart2d.jar
if [ -f "$chart_jar" ]; then classpath=$classpath:$chart_jar; fi

if [ $check -eq 0 ]; then
  [ -f "$chart_jar" ] || echo "lcm_spy.sh: no $chart_jar: lcm-spy runs, without charts" >&2
  # The stock launcher's options, less -Xincgc (removed in Java 9).
  exec java -server -Djava.net.preferIPv4Stack=true -Xmx128m -Xms64m -ea -cp "$classpath" \
    lcm.spy.Spy --lcm-url "$url"
fi

# --check: lcm-spy's entry point loads on this Java, and the types decode a log.
usage=$(java -Djava.awt.headless=true -cp "$classpath" lcm.spy.Spy --help 2>&1 || true)
case "$usage" in
  *"usage: lcm-spy"*) ;;
  *) echo "lcm_spy.sh: lcm.spy.Spy did not start: $usage" >&2; exit 1 ;;
esac
echo "lcm_spy.sh: lcm.spy.Spy starts on $(java -version 2>&1 | head -1); types in $types_jar"
if [ -n "$log" ]; then
  cat >"$work/SwarmbuildLogCheck.java" <<'JAVA'
import java.io.EOFException;
import java.util.Map;
import java.util.TreeMap;
import lcm.logging.Log;

// Decodes every swarmbuild event of a log with the generated Java types.
public class SwarmbuildLogCheck {
  public static void main(String[] args) throws Exception {
    Map<String, Class<?>> types = Map.of(
        "SWARMBUILD_PLACEMENT", swarmbuild_v1.placement_report_t.class,
        "SWARMBUILD_SITES", swarmbuild_v1.site_set_t.class,
        "SWARMBUILD_STATUS", swarmbuild_v1.planner_status_t.class,
        "SWARMBUILD_TARGET", swarmbuild_v1.target_change_t.class,
        "SWARMBUILD_RATES", swarmbuild_v1.rate_update_t.class,
        "SWARMBUILD_CENSUS", swarmbuild_v1.census_t.class,
        "SWARMBUILD_ROBOT_STATE", swarmbuild_v1.robot_state_t.class,
        "SWARMBUILD_FAULT", swarmbuild_v1.fault_event_t.class);
    Map<String, Integer> counts = new TreeMap<>();
    Log log = new Log(args[0], "r");
    try {
      while (true) {
        Log.Event e = log.readNext();
        Class<?> type = types.get(e.channel);
        if (type != null) type.getConstructor(byte[].class).newInstance((Object) e.data);
        counts.merge(e.channel, 1, Integer::sum);
      }
    } catch (EOFException end) {
      // the end of the log
    }
    System.out.println("decoded in Java: " + counts);
  }
}
JAVA
  javac -nowarn -cp "$classpath" -d "$work/classes" "$work/SwarmbuildLogCheck.java"
  java -cp "$classpath:$work/classes" SwarmbuildLogCheck "$log"
fi
