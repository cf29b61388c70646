"""petri.Net on the paper's 3 x 3 demonstrative net (crates/petri/tests/data): the
reachability graph against a breadth-first search written here over the PNML read with
ElementTree, firing, and the invariants (y W = 0, W x = 0 checked on the incidence
matrix built here)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import deque

import numpy as np
import pytest

import autopark as ap

NS = {"p": "http://www.pnml.org/version-2009/grammar/pnml"}


def independent_net(path):
    """(places, transitions, pre, post, m0, capacity) from the PNML, read here."""
    root = ET.parse(path).getroot()
    places, m0, cap = [], [], []
    for p in root.iter("{%s}place" % NS["p"]):
        places.append(p.get("id"))
        im = p.find("p:initialMarking/p:text", NS)
        m0.append(int(im.text) if im is not None else 0)
        c = p.find("p:toolspecific/p:capacity", NS)
        cap.append(int(c.text) if c is not None else None)
    trans = [t.get("id") for t in root.iter("{%s}transition" % NS["p"])]
    pre = np.zeros((len(places), len(trans)), dtype=int)
    post = np.zeros_like(pre)
    for a in root.iter("{%s}arc" % NS["p"]):
        w_el = a.find("p:inscription/p:text", NS)
        w = int(w_el.text) if w_el is not None else 1
        s, t = a.get("source"), a.get("target")
        if s in places:
            pre[places.index(s), trans.index(t)] += w
        else:
            post[places.index(t), trans.index(s)] += w
    return places, trans, pre, post, np.array(m0), cap


def bfs(pre, post, m0, cap):
    seen = {tuple(m0)}
    todo = deque([tuple(m0)])
    edges = set()
    while todo:
        m = np.array(todo.popleft())
        for t in range(pre.shape[1]):
            if np.all(m >= pre[:, t]):
                n = m - pre[:, t] + post[:, t]
                if any(c is not None and n[i] > c for i, c in enumerate(cap)):
                    continue
                edges.add((tuple(m), t, tuple(n)))
                if tuple(n) not in seen:
                    seen.add(tuple(n))
                    todo.append(tuple(n))
    return seen, edges


@pytest.fixture(scope="module")
def paper(root):
    path = root / "crates/petri/tests/data/paper-3x3.pnml"
    return ap.petri.Net.from_pnml(path), independent_net(path)


def test_reachability_equals_an_independent_search(paper):
    net, (places, trans, pre, post, m0, cap) = paper
    assert net.places == places and net.transitions == trans
    assert np.array_equal(net.initial_marking, m0)
    g = net.reachability()
    assert g.complete
    seen, edges = bfs(pre, post, m0, cap)
    assert {tuple(m) for m in g.markings} == seen
    assert len(g.markings) == len(seen) == 10  # the car in one of 9 cells, or parked
    mine = {(tuple(g.markings[a]), trans.index(t), tuple(g.markings[b])) for a, t, b in g.edges}
    assert mine == edges


def test_fire_moves_the_token(paper):
    net, (places, trans, pre, post, m0, cap) = paper
    enabled = net.enabled()
    assert enabled, "the car can move from its start cell"
    t = enabled[0]
    after = net.fire(net.initial_marking, t)
    k = trans.index(t)
    assert np.array_equal(after, m0 - pre[:, k] + post[:, k])
    blocked = next(x for x in trans if x not in enabled)
    with pytest.raises(ap.AutoparkError, match=blocked):
        net.fire(net.initial_marking, blocked)
    with pytest.raises(ap.AutoparkError, match="no such transition"):
        net.fire(net.initial_marking, "T_nowhere")
    with pytest.raises(ap.AutoparkError, match="11 places"):
        net.fire([1, 0], t)


def test_invariants_annul_the_incidence_matrix(paper):
    net, (places, trans, pre, post, m0, cap) = paper
    w = post - pre
    y = net.p_invariants()
    assert y.tolist() == [[1] * 9 + [0, 1], [0] * 9 + [1, 1]]  # the car; the space
    assert np.all(y @ w == 0)
    x = net.t_invariants()
    assert x.shape == (72, len(trans))  # elementary cycles of the cells (crate's count)
    assert np.all(w @ x.T == 0)
    siphons, complete = net.minimal_siphons()
    assert complete and siphons
    # A siphon: every transition that puts a token in it takes one from it.
    for s in siphons:
        idx = [places.index(p) for p in s]
        into = np.any(post[idx, :] > 0, axis=0)
        out_of = np.any(pre[idx, :] > 0, axis=0)
        assert np.all(~into | out_of), s
    traps, complete = net.minimal_traps()
    assert complete and traps


def test_bad_pnml_is_an_error():
    with pytest.raises(ap.AutoparkError):
        ap.petri.Net.from_pnml("<pnml><net id='x'><place/></net>")
