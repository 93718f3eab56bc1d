#!/usr/bin/env python3
"""A client of `limbmatch serve` with the standard library only (urllib).

Submits a design job, waits for it and prints the lightest design found:

    python3 docs/client.py problems/sys_h_kinematic.json --url http://127.0.0.1:8080

--token (or $LIMBMATCH_TOKEN) is sent as "Authorization: Bearer ..." when the
service asks for one. Exit code 0 on a done job, 1 otherwise.
"""
import argparse
import json
import os
import sys
import time
import urllib.error
import urllib.request


def call(url, method="GET", body=None, token=None):
    headers = {"Accept": "application/json"}
    data = None
    if body is not None:
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
        headers["Content-Type"] = "application/json"
    if token:
        headers["Authorization"] = "Bearer " + token
    request = urllib.request.Request(url, data=data, method=method, headers=headers)
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            return response.status, json.loads(response.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"{}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("job", help="design job file (JSON)")
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    parser.add_argument("--token", default=os.environ.get("LIMBMATCH_TOKEN"))
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds to wait")
    args = parser.parse_args()

    with open(args.job, "rb") as f:
        status, answer = call(args.url + "/v1/jobs", "POST", f.read(), args.token)
    while status == 429:  # the queue is full: wait and submit again
        time.sleep(1.0)
        with open(args.job, "rb") as f:
            status, answer = call(args.url + "/v1/jobs", "POST", f.read(), args.token)
    if status != 202:
        error = answer.get("error", {})
        print(f"refused ({status}): {error.get('message')}", file=sys.stderr)
        for p in error.get("problems", []):
            print(f"  {p['path']}: {p['reason']}", file=sys.stderr)
        return 1
    job_url = args.url + "/v1/jobs/" + answer["id"]

    deadline = time.monotonic() + args.timeout
    delay = 0.05
    while True:
        _, job = call(job_url, token=args.token)
        if job["status"] not in ("queued", "running"):
            break
        if time.monotonic() > deadline:
            print(f"job {answer['id']} still {job['status']} after {args.timeout} s", file=sys.stderr)
            return 1
        time.sleep(delay)
        delay = min(delay * 1.5, 1.0)
    if job["status"] != "done":
        print(f"job {answer['id']} {job['status']}: {job.get('error')}", file=sys.stderr)
        return 1

    _, results = call(job_url + "/results", token=args.token)
    designs = [d for d in results["designs"] if d.get("total_mass") is not None]
    if not designs:
        print(f"job {answer['id']}: no design found")
        return 0
    lightest = min(designs, key=lambda d: d["total_mass"])
    print(json.dumps({"job": answer["id"], "label": lightest["label"],
                      "total_mass": lightest["total_mass"],
                      "variables": lightest.get("variables")}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
