"""Sweep throughput (variants per second) on Regional 140: simulation only (the embedded example
profile, a chain parameter varied) and plan plus simulate (the mass varied, so every variant needs its
own plan, in the scenario's mode and in energy-optimal mode), with 1 and 2 workers, in-process and on a Dask local cluster; 2001 and 301 variants, so
that the one-off costs (imports, reading the library) weigh little. On Dask, three figures: what
`railwatt sweep --workers N` gives (a cluster started for the sweep), the same sweep on a cluster
already up, and then a 10001-variant sweep on it (the workers warm). Prints figures; never fails on
timing. Build in release first (./dev.sh bench does)."""

import shutil
import tempfile
import time

from railwatt.sweep import run_sweep

INDICATORS = ["energy_pantograph_net_kwh", "wh_per_km"]
SIM_ONLY = {
    "base": {"general_inputs": {"profile": "regional_140_example"}},
    "axes": [{"path": "train.components.transformer.p_idle_kw", "range": {"start": 1, "stop": 401, "step": 0.2}}],
    "chunk": 200,
    "indicators": INDICATORS,
}
SIM_ONLY_LARGE = {
    **SIM_ONLY,
    "axes": [{"path": "train.components.transformer.p_idle_kw", "range": {"start": 1, "stop": 401, "step": 0.04}}],
}
PLAN_SIM = {
    "base": "default",
    "axes": [{"path": "train.vehicle.mass_t", "range": {"start": 100, "stop": 160, "step": 0.2}}],
    "chunk": 20,
    "indicators": INDICATORS,
}
PLAN_SIM_OPTIMAL = {
    **PLAN_SIM,
    "axes": [*PLAN_SIM["axes"], {"path": "plan_options.mode", "values": ["energy-optimal"]}],
}


def measure(sweep, **kw):
    out = tempfile.mkdtemp()
    try:
        t0 = time.perf_counter()
        t = run_sweep(sweep, out, **kw)
        dt = time.perf_counter() - t0
        assert (t["status"] == "ok").all()
        return len(t) / dt
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main():
    from distributed import LocalCluster

    sweeps = (
        ("simulation only", SIM_ONLY),
        ("plan + simulate", PLAN_SIM),
        ("energy-optimal", PLAN_SIM_OPTIMAL),
    )
    # in-process first: a closed Dask cluster's processes may still be winding down for a while
    for name, sweep in sweeps:
        for workers in (1, 2):
            r = measure(sweep, workers=workers, in_process=True)
            print(f"{name:16s} in-process, {workers} thread(s):  {r:8.1f} variants/s")
    for name, sweep in sweeps:
        for workers in (1, 2):
            r = measure(sweep, workers=workers)
            print(f"{name:16s} Dask local, {workers} worker(s):  {r:8.1f} variants/s (cluster started for the sweep)")
            t0 = time.perf_counter()
            cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
            )
            start = time.perf_counter() - t0
            try:
                r = measure(sweep, scheduler=cluster.scheduler_address)
                print(
                    f"{name:16s} Dask local, {workers} worker(s):  {r:8.1f} variants/s (cluster up: started in {start:.2f} s)"
                )
                if sweep is SIM_ONLY:
                    r = measure(SIM_ONLY_LARGE, scheduler=cluster.scheduler_address)
                    print(
                        f"{name:16s} Dask local, {workers} worker(s):  {r:8.1f} variants/s (then 10001 variants, workers warm)"
                    )
            finally:
                cluster.close()


if __name__ == "__main__":
    main()
