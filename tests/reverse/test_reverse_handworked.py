"""A reversal worked out by hand, step by step, from the algorithm in method.md.

Direct route (min_period 50, now = 400):
  S1 [0,100]   h=350 c=348  A{1} ref left, B{2}
  S2 [100,130] h=20  c=22   C{4} ref right                 (30 ticks: short)
  S3 [130,250] h=100 c=99   D{5} ref left, E{6,8} group
  S4 [250,330] h=190 c=191  F{7} ref right
  S5 [330,400] h=270 c=268  resource (bypass none)

period2=70, heading2=270
  S4: heading2=90,  t=470, keep (70>=50): ticks [400,470] heading 90  compass 11
  S3: heading2=370->10, t=550, keep (80): ticks [470,550] heading 10 compass 279
  S2: heading2=280, t=670, keep (120): ticks [550,670] heading 280 compass 202
  S1: heading2=200, t=700, skip (period2=30 < 50); heading2=350, period2=100, now=700
  base: heading 350+180=530->170, compass 170, ticks [700,800]
"""

from __future__ import annotations

import copy
import dataclasses
import json

import pytest

from routetools.errors import ReverseError
from routetools.io.routefile import parse_route, route_to_document
from routetools.reverse import Mirror, reverse_route, reverse_sources


def obj(id_, left, center, right, kind="landmark"):
    return {
        "id": id_,
        "kind": kind,
        "left": {"dir_deg": left[0], "dist": left[1]},
        "center": {"dir_deg": center[0], "dist": center[1]},
        "right": {"dir_deg": right[0], "dist": right[1]},
    }


DIRECT = {
    "format": "routetools.route",
    "version": 1,
    "kind": "direct",
    "goal": "resource",
    "meta": {"source": "hand"},
    "scenes": [
        {
            "t_start": 0,
            "t_end": 100,
            "heading_deg": 350.0,
            "compass_deg": 348.0,
            "landmarks": [
                {"bypass": "left", "objects": [obj(1, (-10.0, 20.0), (-8.0, 19.0), (-6.0, 20.0))]},
                {"bypass": None, "objects": [obj(2, (5.0, 30.0), (7.0, 29.0), (9.0, 30.0))]},
            ],
        },
        {
            "t_start": 100,
            "t_end": 130,
            "heading_deg": 20.0,
            "compass_deg": 22.0,
            "landmarks": [
                {"bypass": "right", "objects": [obj(4, (0.0, 10.0), (2.0, 9.0), (4.0, 11.0))]}
            ],
        },
        {
            "t_start": 130,
            "t_end": 250,
            "heading_deg": 100.0,
            "compass_deg": 99.0,
            "landmarks": [
                {
                    "bypass": "left",
                    "objects": [obj(5, (-30.0, 25.0), (-28.0, 24.0), (-26.0, 26.0))],
                },
                {
                    "bypass": None,
                    "objects": [
                        obj(6, (40.0, 50.0), (42.0, 49.0), (44.0, 51.0)),
                        obj(8, (46.0, 52.0), (48.0, 53.0), (50.0, 54.0)),
                    ],
                },
            ],
        },
        {
            "t_start": 250,
            "t_end": 330,
            "heading_deg": 190.0,
            "compass_deg": 191.0,
            "landmarks": [
                {"bypass": "right", "objects": [obj(7, (-5.0, 15.0), (-3.0, 14.0), (-1.0, 16.0))]}
            ],
        },
        {
            "t_start": 330,
            "t_end": 400,
            "heading_deg": 270.0,
            "compass_deg": 268.0,
            "landmarks": [
                {
                    "bypass": "none",
                    "objects": [
                        obj("resource", (-2.0, 12.0), (0.0, 11.0), (2.0, 12.0), kind="resource")
                    ],
                }
            ],
        },
    ],
}

EXPECTED_SCENES = [
    {
        "t_start": 400,
        "t_end": 470,
        "heading_deg": 90.0,
        "compass_deg": 11.0,
        "landmarks": [
            {"bypass": "left", "objects": [obj(7, (1.0, 16.0), (3.0, 14.0), (5.0, 15.0))]}
        ],
    },
    {
        "t_start": 470,
        "t_end": 550,
        "heading_deg": 10.0,
        "compass_deg": 279.0,
        "landmarks": [
            {
                "bypass": None,
                "objects": [
                    obj(8, (-50.0, 54.0), (-48.0, 53.0), (-46.0, 52.0)),
                    obj(6, (-44.0, 51.0), (-42.0, 49.0), (-40.0, 50.0)),
                ],
            },
            {"bypass": "right", "objects": [obj(5, (26.0, 26.0), (28.0, 24.0), (30.0, 25.0))]},
        ],
    },
    {
        "t_start": 550,
        "t_end": 670,
        "heading_deg": 280.0,
        "compass_deg": 202.0,
        "landmarks": [
            {"bypass": "left", "objects": [obj(4, (-4.0, 11.0), (-2.0, 9.0), (0.0, 10.0))]}
        ],
    },
    {
        "t_start": 700,
        "t_end": 800,
        "heading_deg": 170.0,
        "compass_deg": 170.0,
        "landmarks": [
            {
                "bypass": "none",
                "objects": [
                    {"id": "base", "kind": "base", "left": None, "center": None, "right": None}
                ],
            }
        ],
    },
]


def test_handworked_reversal_field_for_field():
    route = parse_route(json.dumps(DIRECT), "hand")
    back = route_to_document(reverse_route(route))
    assert back["kind"] == "reverse"
    assert back["goal"] == "base"
    assert back["scenes"] == EXPECTED_SCENES
    assert back["meta"]["source"] == "hand"
    assert back["meta"]["reverse"]["min_period_ticks"] == 50
    # by hand (above): the kept reverse scenes come from S4, S3 and S2 (indices 3, 2, 1)
    assert back["meta"]["reverse"]["sources"] == [3, 2, 1]


def test_the_mirror_method_given_is_the_hand_worked_reversal():
    route = parse_route(json.dumps(DIRECT), "hand")
    back = route_to_document(reverse_route(route, method=Mirror()))
    assert back["scenes"] == EXPECTED_SCENES
    # the record, key for key and in order (by hand: now = S5's end, 3 of 5 scenes kept)
    assert list(back["meta"]["reverse"].items()) == [
        ("method", "mirror"),
        ("min_period_ticks", 50),
        ("now_tick", 400),
        ("direct_scenes", 5),
        ("kept_scenes", 3),
        ("sources", [3, 2, 1]),
    ]


def test_min_period_zero_keeps_every_scene_and_now_shifts_ticks():
    route = parse_route(json.dumps(DIRECT), "hand")
    back = reverse_route(route, min_period_ticks=0, now_tick=1000)
    # by hand: periods assigned are 70, 80, 120, 30 -> ticks from 1000
    assert [(s.t_start_tick, s.t_end_tick) for s in back.scenes] == [
        (1000, 1070),
        (1070, 1150),
        (1150, 1270),
        (1270, 1300),
        (1300, 1400),
    ]
    # S1 kept now: heading 20+180=200, compass 348+180=528->168, mirrored A becomes ref right
    first = back.scenes[3]
    assert (first.heading_deg, first.compass_deg) == (200.0, 168.0)
    assert [lm.bypass.value if lm.bypass else None for lm in first.landmarks] == [None, "right"]
    assert [o.id for lm in first.landmarks for o in lm.objects] == [2, 1]
    assert reverse_sources(back) == (3, 2, 1, 0)


def test_a_reverse_route_without_its_sources_is_refused():
    back = reverse_route(parse_route(json.dumps(DIRECT), "hand"))
    reverse = {k: v for k, v in back.meta["reverse"].items() if k != "sources"}
    old = dataclasses.replace(back, meta={**back.meta, "reverse": reverse})
    with pytest.raises(ReverseError, match=r"meta\.reverse\.sources"):
        reverse_sources(old)
    with pytest.raises(ReverseError, match=r"meta\.reverse\.sources"):
        reverse_sources(parse_route(json.dumps(DIRECT), "hand"))  # a direct route


def test_input_document_and_route_unchanged():
    pristine = copy.deepcopy(DIRECT)
    route = parse_route(json.dumps(DIRECT), "hand")
    before = route_to_document(route)
    reverse_route(route)
    assert route_to_document(route) == before
    assert pristine == DIRECT
