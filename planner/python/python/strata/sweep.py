"""Scale-out on Ray: sweeps of plans or grasp evaluations as Ray tasks, and the BCH table by
multidegree class.

Ray is optional (``pip install ray``); every function here takes the work apart into
independent tasks, runs them where Ray puts them (a local Ray, or a cluster: ``ray start
--head`` on one machine, ``ray start --address=HEAD:6379`` on the others, then
``ray.init(address="auto")`` before calling these), and puts the results back in order, so a
sweep's result is the serial run's, item for item.

    >>> import ray, strata.sweep
    >>> ray.init(num_cpus=2)                                          # doctest: +SKIP
    >>> strata.sweep.map(lambda x: x * x, range(10))                  # doctest: +SKIP
    [0, 1, 4, 9, 16, 25, 36, 49, 64, 81]
    >>> strata.sweep.bch_table(2, 16) == strata.bch_table(2, 16)      # doctest: +SKIP
    True
"""

import strata


def _ray():
    try:
        import ray
    except ImportError as e:  # pragma: no cover - the tests install ray
        raise strata.StrataError("strata.sweep needs Ray: pip install ray") from e
    if not ray.is_initialized():
        ray.init()
    return ray


def _chunks(items, n):
    """``items`` in ``n`` contiguous chunks of near-equal size (order kept)."""
    k, r = divmod(len(items), n)
    out, at = [], 0
    for i in range(n):
        size = k + (1 if i < r else 0)
        if size:
            out.append(items[at : at + size])
        at += size
    return out


def map(fn, items, chunks=None):
    """``[fn(x) for x in items]`` as Ray tasks, in order: the items in ``chunks`` contiguous
    batches (default: twice the cluster's CPUs), one task each, so a task's overhead is paid
    once per batch rather than per item. ``fn`` must be picklable (a module function or a
    lambda)."""
    ray = _ray()
    items = list(items)
    n = chunks or max(1, 2 * int(ray.cluster_resources().get("CPU", 1)))

    @ray.remote
    def batch(part):
        return [fn(x) for x in part]

    parts = ray.get([batch.remote(p) for p in _chunks(items, n)])
    return [y for part in parts for y in part]


def bch_table(m, k, format="text", chunks=None):
    """The Lyndon BCH table of ``m`` generators to degree ``k`` with its multidegree classes
    computed as Ray tasks (the largest classes first, spread over ``chunks`` tasks), merged into
    the same text ``strata.bch_table`` (and ``strata bch``) writes, byte for byte."""
    ray = _ray()
    classes = strata.bch_classes(m, k)
    n = chunks or max(1, 4 * int(ray.cluster_resources().get("CPU", 1)))
    # deal the classes out largest first, round robin, so the tasks take about as long
    order = sorted(classes, key=lambda c: -sum(c))
    deals = [order[i::n] for i in range(n) if order[i::n]]

    @ray.remote
    def classes_of(part):
        return [t for c in part for t in strata.bch_class(m, c)]

    terms = [t for part in ray.get([classes_of.remote(d) for d in deals]) for t in part]
    return strata.bch_merge(m, k, terms, format)
