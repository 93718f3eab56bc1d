#!/usr/bin/env python3
"""The service against the process path, in one run (README "Service"):

- POST /v1/simulate round trips per second on the Sys H swing
  (problems/sys_h_swing.json, 201 samples, a 154 kB answer) from 1 and 4
  concurrent clients (keep-alive connections), against `limbmatch simulate`
  started as a process per swing;
- GET /v1/jobs/{id} status polls per second (1 and 4 clients);
- a job through the service (submit, poll every 2 ms, fetch results.json)
  against `limbmatch run` on the same job and as many threads: the overhead
  is the difference of the medians; and the service's time around the run
  (the round trip less the running time the job records).

Every rate is the median of --rounds measurements of --seconds each. The
rates are measured twice: from Python's http.client (threads, one GIL, so
it saturates before the service does) and from serve_load, a C++ client
(benchmarks/serve_load.cpp, built beside the benchmarks; --load-client).

    /usr/bin/python3 benchmarks/harness/serve_bench.py --cli build/limbmatch [--seconds 1]

--server names another limbmatch to serve (e.g. an older build, to compare
in one run); --cli stays the process path. Prints one JSON document;
nothing is asserted (timings never are).
"""
import argparse
import http.client
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def start_server(cli, data):
    log = open(os.path.join(data, "serve.log"), "w+")
    proc = subprocess.Popen([cli, "serve", "--data", os.path.join(data, "service"), "--port", "0",
                             "--quiet", "--max-queue", "1000"], stderr=log, stdout=log)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        log.seek(0)
        m = re.search(r"serving on http://127\.0\.0\.1:(\d+)", log.read())
        if m:
            return proc, int(m.group(1))
        time.sleep(0.01)
    proc.kill()
    raise RuntimeError("the service did not start")


def rate(port, n_clients, seconds, request):
    """Requests per second from n_clients threads, each on one keep-alive connection."""
    counts = [0] * n_clients
    stop = time.monotonic() + seconds
    errors = []

    def client(i):
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        try:
            while time.monotonic() < stop:
                method, path, body = request()
                headers = {"Content-Type": "application/json"} if body is not None else {}
                conn.request(method, path, body=body, headers=headers)
                r = conn.getresponse()
                r.read()
                if r.status != 200:
                    errors.append(r.status)
                    return
                counts[i] += 1
        finally:
            conn.close()

    t0 = time.monotonic()
    threads = [threading.Thread(target=client, args=(i,)) for i in range(n_clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    elapsed = time.monotonic() - t0
    if errors:
        raise RuntimeError(f"status {errors[0]}")
    return sum(counts) / elapsed


def process_rate(cli, swing, seconds):
    n = 0
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        subprocess.run([cli, "simulate", swing], stdout=subprocess.DEVNULL, check=True)
        n += 1
    return n / (time.monotonic() - t0)


def native_rate(client, port, n_clients, seconds, method, path, body_file=None):
    """Requests per second from serve_load (C++, one keep-alive connection per thread)."""
    cmd = [client, str(port), str(n_clients), str(seconds), method, path]
    if body_file:
        cmd.append(body_file)
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["per_s"]


def median_of(rounds, measure):
    return statistics.median(measure() for _ in range(rounds))


def job_through_service(port, job_text):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    t0 = time.monotonic()
    conn.request("POST", "/v1/jobs", body=job_text, headers={"Content-Type": "application/json"})
    r = conn.getresponse()
    job_id = json.loads(r.read())["id"]
    while True:
        conn.request("GET", "/v1/jobs/" + job_id)
        job = json.loads(conn.getresponse().read())
        if job["status"] not in ("queued", "running"):
            break
        time.sleep(0.002)
    conn.request("GET", f"/v1/jobs/{job_id}/results")
    conn.getresponse().read()
    conn.close()
    if job["status"] != "done":
        raise RuntimeError("job " + job["status"])
    # The whole round trip, and the job's running time as the service recorded it.
    return time.monotonic() - t0, job["seconds"]["running"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "limbmatch"))
    parser.add_argument("--server", help="the limbmatch that serves (default: --cli)")
    parser.add_argument("--load-client", help="serve_load (default: benchmarks/serve_load beside --cli)")
    parser.add_argument("--seconds", type=float, default=1.0, help="per measured rate")
    parser.add_argument("--rounds", type=int, default=5, help="measurements per rate (the median)")
    parser.add_argument("--repeats", type=int, default=7, help="jobs per path")
    parser.add_argument("--job", default=os.path.join(ROOT, "problems", "sys_h_kinematic.json"))
    args = parser.parse_args()
    client = args.load_client or os.path.join(os.path.dirname(os.path.abspath(args.cli)),
                                              "benchmarks", "serve_load")
    if not os.access(client, os.X_OK):
        client = None
    swing = os.path.join(ROOT, "problems", "sys_h_swing.json")
    swing_text = open(swing, "rb").read()
    job_text = open(args.job, "rb").read()
    data = tempfile.mkdtemp(prefix="limbmatch_serve_bench_")
    proc, port = start_server(args.server or args.cli, data)
    out = {"cores": os.cpu_count(), "load_start": os.getloadavg(), "seconds": args.seconds,
           "rounds": args.rounds, "native_client": client is not None}
    try:
        proc_rate = median_of(args.rounds, lambda: process_rate(args.cli, swing, args.seconds))
        out["simulate_process_per_s"] = proc_rate
        for n in (1, 4):
            r = median_of(args.rounds, lambda: rate(
                port, n, args.seconds, lambda: ("POST", "/v1/simulate", swing_text)))
            out[f"simulate_service_{n}_clients_per_s"] = r
            out[f"simulate_speedup_{n}_clients"] = r / proc_rate
            if client:
                r = median_of(args.rounds, lambda: native_rate(
                    client, port, n, args.seconds, "POST", "/v1/simulate", swing))
                out[f"simulate_service_{n}_native_clients_per_s"] = r
                out[f"simulate_speedup_{n}_native_clients"] = r / proc_rate

        conn = http.client.HTTPConnection("127.0.0.1", port)
        conn.request("POST", "/v1/jobs", body=job_text, headers={"Content-Type": "application/json"})
        job_id = json.loads(conn.getresponse().read())["id"]
        conn.close()
        for n in (1, 4):
            out[f"status_polls_{n}_clients_per_s"] = median_of(args.rounds, lambda: rate(
                port, n, args.seconds, lambda: ("GET", "/v1/jobs/" + job_id, None)))
            if client:
                out[f"status_polls_{n}_native_clients_per_s"] = median_of(
                    args.rounds, lambda: native_rate(client, port, n, args.seconds, "GET",
                                                     "/v1/jobs/" + job_id))

        # The same job on as many threads each way: the service gives a job
        # its share of the cores (threads_per_job), `limbmatch run` all.
        conn = http.client.HTTPConnection("127.0.0.1", port)
        conn.request("GET", "/v1/health")
        threads = json.loads(conn.getresponse().read())["threads_per_job"]
        conn.close()
        out["job_threads"] = threads
        service, cli, around = [], [], []
        for i in range(args.repeats):
            total, running = job_through_service(port, job_text)
            service.append(total)
            around.append(total - running)
            outdir = os.path.join(data, f"cli{i}")
            t0 = time.monotonic()
            subprocess.run([args.cli, "run", args.job, "--out", outdir, "--quiet",
                            "--threads", str(threads)], check=True)
            cli.append(time.monotonic() - t0)
        out["job_service_median_s"] = statistics.median(service)
        out["job_cli_median_s"] = statistics.median(cli)
        out["job_overhead_ms"] = 1000 * (statistics.median(service) - statistics.median(cli))
        # What the service adds around the run itself: submit (a synced
        # commit), the wait for a job thread, the last commit, polling, results.
        out["job_around_run_median_ms"] = 1000 * statistics.median(around)
    finally:
        proc.terminate()
        proc.wait(timeout=10)
        shutil.rmtree(data, ignore_errors=True)
    out["load_end"] = os.getloadavg()
    json.dump(out, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
