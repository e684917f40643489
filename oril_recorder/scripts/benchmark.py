#!/usr/bin/env python3
"""Benchmark: oril_recorder against stock `rosbag record` on the same streams.

Both recorders subscribe to one publisher (64x64 rgb8 images + joint_states)
in the same run, on a private ROS master:
  1. CPU time and peak RSS of each recorder over --duration seconds
     (images at --image-rate, joint states at --joint-rate); CPU while
     recording (from the first published message to the recorder's exit,
     closing the bag included) is printed beside the total with start-up;
  2. the highest image rate each one records with zero drops, from a sweep
     of short runs (--sweep-duration) over --sweep-rates.
Figures are printed, with oril/rosbag ratios. Needs a sourced workspace
(`source ws/devel/setup.bash`); run with the system python3.

  rosrun oril_recorder benchmark.py --duration 120
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import rosbag
import yaml

SAMPLE_PERIOD_S = 0.5
STOCK_RECORD = "/usr/lib/rosbag/record"  # what `rosbag record` runs
TOPICS = ["/camera/image_raw", "/joint_states"]
EPISODE_TOPIC = "/episode"


def cpu_seconds(pid):
    """CPU time of a whole process (every thread, exited ones included) from
    the kernel's per-process CPU-time clock: scheduler run time in ns, not the
    10 ms ticks of /proc/PID/stat, which made 30 s runs of a 2%-of-a-core
    recorder vary by 2x. The clock id is Linux's MAKE_PROCESS_CPUCLOCK(pid,
    CPUCLOCK_SCHED), what clock_getcpuclockid(3) returns."""
    return time.clock_gettime((~pid << 3) | 2)


def proc_stats(pid):
    """(cpu seconds, peak RSS [kB]) of a process; None once it is gone."""
    try:
        cpu = cpu_seconds(pid)
        with open(f"/proc/{pid}/status") as f:
            hwm = re.search(r"VmHWM:\s+(\d+)", f.read())
        return cpu, int(hwm.group(1)) if hwm else 0
    except OSError:  # gone
        return None


def executable(name, env):
    """Path of an oril_recorder executable: started directly, not through
    rosrun, so that no shell or `find` of rosrun counts as the recorder's CPU
    (rosbag's worker is started directly too)."""
    found = subprocess.run(["catkin_find", "--libexec", "oril_recorder", name],
                           env=env, check=True, capture_output=True,
                           text=True).stdout.split()
    if not found:
        raise RuntimeError(f"oril_recorder's {name} is not built")
    return found[0]


def start(cmd, env, log):
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop(proc, timeout=20):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def stop_recorder(proc, timeout=20):
    """SIGINT (as a user stops a recorder), then the total CPU seconds of the
    process with its shutdown (closing the bag) from its rusage, which the
    kernel sums from the same ns run time as cpu_seconds()."""
    proc.send_signal(signal.SIGINT)
    deadline = time.monotonic() + timeout
    flags = os.WNOHANG
    while True:
        pid, status, usage = os.wait4(proc.pid, flags)
        if pid:
            proc.returncode = os.waitstatus_to_exitcode(status)
            return usage.ru_utime + usage.ru_stime
        if time.monotonic() > deadline:
            proc.kill()
            flags = 0
        time.sleep(0.05)


def run_trial(env, work, image_rate, joint_rate, duration, tag, queue,
              extra=()):
    """One run of both recorders; returns per-recorder figures."""
    ours_dir = os.path.join(work, f"{tag}_oril")
    stock_dir = os.path.join(work, f"{tag}_rosbag")
    os.makedirs(stock_dir)
    log = open(os.path.join(work, f"{tag}.log"), "w")
    # ~topics was set on the parameter server for this node name.
    ours = start([executable("recorder_node", env),
                  f"__name:=bench_recorder_{tag}", f"_dir:={ours_dir}",
                  f"_subscriber_queue:={queue}", *("_" + p for p in extra)],
                 env, log)
    stock = start([STOCK_RECORD, "-O", os.path.join(stock_dir, "bench.bag"),
                   *TOPICS, EPISODE_TOPIC, f"__name:=bench_rosbag_{tag}"],
                  env, log)
    publisher = subprocess.Popen(
        ["rosrun", "oril_recorder", "stream_publisher_node",
         f"__name:=bench_publisher_{tag}", "_subscribers:=2",
         f"_duration:={duration}", f"_image_rate:={image_rate}",
         f"_joint_rate:={joint_rate}", "_between:=0"],
        env=env, stdout=subprocess.PIPE, stderr=log, text=True)
    recorders = (("oril", ours), ("rosbag", stock))
    peak_rss = {"oril": 0, "rosbag": 0}
    at_stream = {}
    total_cpu = {}
    try:
        def sample():
            for name, proc in recorders:
                s = proc_stats(proc.pid)
                if s:
                    peak_rss[name] = max(peak_rss[name], s[1])

        # The publisher prints STREAMING once both recorders are subscribed
        # and settled, just before its first message: start-up ends there.
        for line in publisher.stdout:
            if line.strip() == "STREAMING":
                break
        else:
            raise RuntimeError(f"publisher failed ({tag}); see {log.name}")
        stream_start = time.monotonic()
        at_stream = {name: cpu_seconds(proc.pid) for name, proc in recorders}
        while publisher.poll() is None:
            sample()
            time.sleep(SAMPLE_PERIOD_S)
        out = publisher.stdout.read()
        m = re.search(r"PUBLISHED images=(\d+) joints=(\d+)", out)
        if not m:
            raise RuntimeError(f"publisher failed ({tag}); see {log.name}")
        published = {TOPICS[0]: int(m.group(1)), TOPICS[1]: int(m.group(2))}
        time.sleep(1.0)  # post-roll and queues
        sample()
        for name, proc in recorders:
            total_cpu[name] = stop_recorder(proc)
        window_s = time.monotonic() - stream_start
    finally:
        for _, proc in recorders:
            stop(proc)
        stop(publisher)
        log.close()

    def counts(path):
        with rosbag.Bag(path) as bag:
            info = bag.get_type_and_topic_info().topics
            return {t: info[t].message_count if t in info else 0 for t in TOPICS}

    ours_bag = os.path.join(ours_dir, "stream_ep_timed.bag")
    ours_counts = counts(ours_bag)
    with open(os.path.join(ours_dir, "stream_ep_timed.yaml")) as f:
        summary = yaml.safe_load(f)
    stock_counts = counts(os.path.join(stock_dir, "bench.bag"))
    figures = {"published": published, "window_s": window_s}
    for name in ("oril", "rosbag"):
        figures[name] = {"cpu_s": total_cpu[name],
                         "stream_cpu_s": total_cpu[name] - at_stream[name],
                         "rss_kb": peak_rss[name]}
    figures["oril"].update(
        counts=ours_counts,
        dropped=summary["dropped"] + summary["seq_missing"],
        lossless=ours_counts == published and summary["dropped"] == 0 and
        summary["seq_missing"] == 0)
    figures["rosbag"].update(counts=stock_counts,
                             lossless=stock_counts == published)
    return figures


def ratio(a, b):
    return a / b if b else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--duration", type=float, default=120.0,
                        help="main run length [s] (the issue's figure: 120)")
    parser.add_argument("--image-rate", type=float, default=50.0, help="[Hz]")
    parser.add_argument("--joint-rate", type=float, default=100.0, help="[Hz]")
    parser.add_argument("--sweep-rates", default="50,100,200,400,800,1600",
                        help="image rates of the zero-drop sweep [Hz]")
    parser.add_argument("--sweep-duration", type=float, default=10.0,
                        help="length of each sweep run [s]")
    parser.add_argument("--subscriber-queue", type=int, default=100,
                        help="oril_recorder's ~subscriber_queue; 100 is what "
                        "rosbag record uses (like for like); the node's "
                        "default is 1000")
    parser.add_argument("--recorder-param", action="append", default=[],
                        metavar="NAME:=VALUE",
                        help="a private parameter of oril_recorder for every "
                        "run (repeatable), e.g. callback_threads:=1")
    parser.add_argument("--port", type=int, default=11411,
                        help="port of the private ROS master")
    parser.add_argument("--keep", action="store_true", help="keep the bags")
    parser.add_argument("--json", help="also write the main run's figures here")
    args = parser.parse_args()

    env = dict(os.environ)
    env["ROS_MASTER_URI"] = f"http://localhost:{args.port}"
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    work = tempfile.mkdtemp(prefix="oril_recorder_bench_")
    core = subprocess.Popen(["roscore", "-p", str(args.port)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        time.sleep(3.0)
        # Each recorder node reads ~topics; set them for every run's name.
        main_tag = "main"
        rates = [float(r) for r in args.sweep_rates.split(",") if r]
        for tag in [main_tag] + [f"sweep{int(r)}" for r in rates]:
            subprocess.run(["rosparam", "set", f"/bench_recorder_{tag}/topics",
                            "[camera/image_raw, joint_states]"], env=env,
                           check=True)

        print(f"== main run: {args.duration:.0f} s, 64x64 rgb8 at "
              f"{args.image_rate:g} Hz + joint_states at {args.joint_rate:g} Hz"
              f" (oril ~subscriber_queue {args.subscriber_queue}, rosbag 100"
              f"{''.join(', ' + p for p in args.recorder_param)})")
        r = run_trial(env, work, args.image_rate, args.joint_rate,
                      args.duration, main_tag, args.subscriber_queue,
                      args.recorder_param)
        for name in ("oril", "rosbag"):
            f = r[name]
            print(f"  {name:7s} CPU while recording {f['stream_cpu_s']:7.3f} s "
                  f"({100 * f['stream_cpu_s'] / r['window_s']:5.2f} % of one "
                  f"core), with start-up and shutdown {f['cpu_s']:7.3f} s  "
                  f"peak RSS {f['rss_kb'] / 1024:7.1f} MiB  "
                  f"recorded {f['counts']} of {r['published']}  "
                  f"lossless {f['lossless']}")
        print(f"  ratio oril/rosbag: CPU while recording "
              f"{ratio(r['oril']['stream_cpu_s'], r['rosbag']['stream_cpu_s']):.3f}"
              f"  with start-up and shutdown {ratio(r['oril']['cpu_s'], r['rosbag']['cpu_s']):.3f}"
              f"  peak RSS {ratio(r['oril']['rss_kb'], r['rosbag']['rss_kb']):.2f}")
        if args.json:
            with open(args.json, "w") as f:
                json.dump(r, f, indent=1)

        if not rates:
            return 0
        print(f"== zero-drop sweep: {args.sweep_duration:g} s per rate")
        best = {"oril": 0.0, "rosbag": 0.0}
        for rate in rates:
            s = run_trial(env, work, rate, args.joint_rate, args.sweep_duration,
                          f"sweep{int(rate)}", args.subscriber_queue,
                          args.recorder_param)
            achieved = s["published"][TOPICS[0]] / args.sweep_duration
            line = f"  {rate:6g} Hz (published {achieved:7.1f} Hz):"
            for name in ("oril", "rosbag"):
                ok = s[name]["lossless"]
                if ok:
                    best[name] = max(best[name], achieved)
                line += f"  {name} {'no drops' if ok else 'DROPS ' + str(s[name]['counts'])}"
            print(line)
        print(f"  highest image rate with zero drops: oril {best['oril']:.1f} Hz, "
              f"rosbag {best['rosbag']:.1f} Hz, ratio "
              f"{ratio(best['oril'], best['rosbag']):.2f}"
              " (the sweep's top rate bounds both)")
    finally:
        core.send_signal(signal.SIGINT)
        core.wait(20)
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print(f"bags kept in {work}")


if __name__ == "__main__":
    sys.exit(main())
