"""The allow-list of ``net.netconvert_args``: netconvert options that only shape the network.

A scenario folder is data, so its netconvert arguments must not name a file netconvert reads
or writes (``--log``, ``--output-file``, ``--plain-output-prefix``, ``-c``, ``--error-log``,
...). The lists below are SUMO 1.28's ``netconvert --help`` sections Processing, Building
Defaults, TLS Building, Ramp Guessing, Edge Removal, Unregulated Nodes, Junctions, Pedestrian,
Bicycle, Railway, Projection (without ``--proj``) and Formats, less every option of type FILE
and every option whose name has an ``output``, ``file``, ``prefix``, ``log``, ``dir``,
``input``, ``save``, ``configuration``, ``schema`` or ``template`` part; from Report and Random
Number only ``--no-warnings``, ``--aggregate-warnings``, ``--ignore-errors*`` and ``--seed``.
tests/test_input_safety.py checks them against the installed ``netconvert --help``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

#: options that take a value (``--opt v`` or ``--opt=v``)
VALUE_OPTIONS: frozenset[str] = frozenset({
    'aggregate-warnings', 'bikelanes.guess.exclude', 'bikelanes.guess.max-speed',
    'bikelanes.guess.min-speed', 'construction-date', 'crossings.guess.speed-threshold',
    'default.allow', 'default.bikelane-width', 'default.connection-length',
    'default.connection.cont-pos', 'default.crossing-speed', 'default.crossing-width',
    'default.disallow', 'default.friction', 'default.junctions.radius',
    'default.junctions.type', 'default.lanenumber', 'default.lanewidth', 'default.priority',
    'default.right-of-way', 'default.sidewalk-width', 'default.speed', 'default.spreadtype',
    'default.type', 'default.walkingarea-speed', 'discard-params', 'edges.join-tram-dist',
    'fringe.guess.speed-threshold', 'geometry.check-overlap',
    'geometry.check-overlap.vertical-threshold', 'geometry.junction-mismatch-threshold',
    'geometry.max-angle', 'geometry.max-grade', 'geometry.max-segment-length',
    'geometry.min-dist', 'geometry.min-radius', 'geometry.remove.keep-edges.explicit',
    'geometry.remove.max-junction-size', 'geometry.remove.min-length',
    'geometry.remove.width-tolerance', 'ignore-change-restrictions',
    'internal-junctions.vehicle-width', 'junctions.attach-removed', 'junctions.corner-detail',
    'junctions.internal-link-detail', 'junctions.join-dist', 'junctions.join-exclude',
    'junctions.join-same', 'junctions.join.parallel-threshold', 'junctions.limit-turn-speed',
    'junctions.limit-turn-speed.min-angle', 'junctions.limit-turn-speed.min-angle.railway',
    'junctions.limit-turn-speed.warn.straight', 'junctions.limit-turn-speed.warn.turn',
    'junctions.right-before-left.speed-threshold', 'junctions.scurve-stretch',
    'junctions.small-radius', 'keep-edges.by-type', 'keep-edges.by-vclass',
    'keep-edges.components', 'keep-edges.explicit', 'keep-edges.in-boundary',
    'keep-edges.in-geo-boundary', 'keep-edges.min-speed', 'keep-lanes.min-width',
    'keep-nodes-unregulated.explicit', 'max-join-ids', 'numerical-ids.edge-start',
    'numerical-ids.node-start', 'offset.x', 'offset.y', 'offset.z',
    'opendrive.advance-stopline', 'opendrive.curve-resolution', 'opendrive.min-width',
    'osm.extra-attributes', 'osm.layer-elevation', 'osm.layer-elevation.max-grade',
    'osm.railsignals', 'osm.speedlimit-none', 'proj.rotate', 'proj.scale', 'ptline.match-dist',
    'railway.access-distance', 'railway.access-factor', 'railway.max-accesses',
    'railway.signal.permit-unsignalized', 'railway.topology.ptline-priority',
    'railway.topology.repair.bidi-penalty', 'ramps.max-ramp-speed', 'ramps.min-highway-speed',
    'ramps.min-weave-length', 'ramps.ramp-length', 'ramps.set', 'ramps.unset',
    'remove-edges.by-type', 'remove-edges.by-vclass', 'remove-edges.explicit',
    'roundabouts.guess.max-length', 'roundabouts.visibility-distance', 'seed',
    'shapefile.add-params', 'shapefile.from-id', 'shapefile.laneNumber', 'shapefile.length',
    'shapefile.name', 'shapefile.node-join-dist', 'shapefile.speed', 'shapefile.street-id',
    'shapefile.to-id', 'shapefile.type-id', 'shapefile.width', 'sidewalks.guess.exclude',
    'sidewalks.guess.max-speed', 'sidewalks.guess.min-speed', 'speed.factor', 'speed.minimum',
    'speed.offset', 'tls.allred.time', 'tls.crossing-clearance.time', 'tls.crossing-min.time',
    'tls.cycle.time', 'tls.default-type', 'tls.green.time', 'tls.guess-signals.dist',
    'tls.guess-signals.slack', 'tls.guess.threshold', 'tls.half-offset', 'tls.join-dist',
    'tls.join-exclude', 'tls.layout', 'tls.left-green.time', 'tls.max-dur', 'tls.min-dur',
    'tls.minor-left.max-speed', 'tls.nema.red', 'tls.nema.vehExt', 'tls.nema.yellow',
    'tls.quarter-offset', 'tls.red.time', 'tls.scramble.time', 'tls.set', 'tls.unset',
    'tls.yellow.min-decel', 'tls.yellow.time', 'vissim.default-speed', 'vissim.join-distance',
    'vissim.speed-norm', 'visum.connector-speeds', 'visum.connectors-lane-number',
    'visum.lanes-from-capacity.norm', 'walkingareas.join-dist',
})
#: switches (``--opt``, ``--opt true|false`` or ``--opt=true|false``)
BOOL_OPTIONS: frozenset[str] = frozenset({
    'bikelanes.guess', 'bikelanes.guess.from-permissions', 'check-lane-foes.all',
    'check-lane-foes.roundabout', 'crossings.guess', 'crossings.guess.roundabout-priority',
    'default.junctions.keep-clear', 'dismiss-vclasses', 'dlr-navteq.keep-length',
    'dlr-navteq.tolerant-permissions', 'edges.join', 'flatten', 'flip-y-axis', 'fringe.guess',
    'geometry.avoid-overlap', 'geometry.max-angle.fix', 'geometry.max-grade.fix',
    'geometry.min-radius.fix', 'geometry.min-radius.fix.railways', 'geometry.remove',
    'geometry.remove.keep-ptstops', 'geometry.split', 'ignore-errors',
    'ignore-errors.connections', 'ignore-errors.edge-type', 'ignore-widths', 'join-lanes',
    'junctions.endpoint-shape', 'junctions.higher-speed', 'junctions.join',
    'junctions.join-reset', 'junctions.join-turns', 'junctions.left-before-right',
    'junctions.minimal-shape', 'keep-edges.postload', 'keep-nodes-unregulated',
    'keep-nodes-unregulated.district-nodes', 'lefthand', 'matsim.keep-length',
    'matsim.lanes-from-capacity', 'no-internal-links', 'no-left-connections', 'no-turnarounds',
    'no-turnarounds.except-deadend', 'no-turnarounds.except-turnlane', 'no-turnarounds.fringe',
    'no-turnarounds.geometry', 'no-turnarounds.tls', 'no-warnings', 'numerical-ids',
    'offset.disable-normalization', 'opendrive.ignore-misplaced-signals',
    'opendrive.import-all-lanes', 'opendrive.internal-shapes', 'opendrive.lane-shapes',
    'opendrive.position-ids', 'opendrive.signal-groups', 'opposites.guess',
    'opposites.guess.fix-lengths', 'osm.all-attributes', 'osm.annotate-defaults',
    'osm.bike-access', 'osm.crossings', 'osm.elevation', 'osm.lane-access',
    'osm.oneway-reverse-sidewalk', 'osm.oneway-spread-right', 'osm.sidewalks',
    'osm.skip-duplicates-check', 'osm.turn-lanes', 'plain.extend-edge-shape', 'proj.dhdn',
    'proj.dhdnutm', 'proj.inverse', 'proj.plain-geo', 'proj.utm', 'railway.geometry.straighten',
    'railway.signal.guess.by-stops', 'railway.signal.guess.by-stops.split',
    'railway.signals.discard', 'railway.topology.all-bidi',
    'railway.topology.direction-priority', 'railway.topology.extend-priority',
    'railway.topology.repair', 'railway.topology.repair.connect-straight',
    'railway.topology.repair.minimal', 'railway.topology.repair.stop-turn', 'ramps.guess',
    'ramps.guess-acceleration-lanes', 'ramps.no-split', 'rectangular-lane-cut',
    'remove-edges.isolated', 'roundabouts.guess', 'shapefile.all-bidirectional',
    'shapefile.guess-projection', 'shapefile.traditional-axis-mapping',
    'shapefile.use-defaults-on-failure', 'sidewalks.guess', 'sidewalks.guess.from-permissions',
    'simple-projection', 'speed-in-kmh', 'tls.discard-loaded', 'tls.discard-simple',
    'tls.group-signals', 'tls.guess', 'tls.guess-signals', 'tls.guess.joining',
    'tls.ignore-internal-junction-jam', 'tls.join', 'tls.no-mixed', 'tls.rebuild',
    'tls.taz-nodes', 'tls.uncontrolled-within', 'tls.ungroup-signals', 'tls.yellow.patch-small',
    'vissim.report-unset-speeds', 'visum.no-connectors', 'visum.recompute-lane-number',
    'visum.use-type-laneno', 'visum.use-type-priority', 'visum.use-type-speed',
    'visum.verbose-warnings', 'walkingareas',
})
_BOOL_WORDS = frozenset({"true", "false", "on", "off", "yes", "no", "1", "0", "x", "-"})
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def netconvert_args_problem(args: Sequence[str]) -> str | None:
    """Why ``args`` (extra netconvert arguments) are refused, or None when every one is an
    allowed option followed by its value (a switch: optionally ``true``/``false``)."""
    i = 0
    while i < len(args):
        token = args[i]
        name, eq, value = token.partition("=")
        if not name.startswith("--"):
            if name.startswith("-") and len(name) > 1:
                return f"{token!r}: short options are refused, use the long form"
            return f"{token!r}: not an option (a value must follow the option it belongs to)"
        option = name[2:]
        if option in BOOL_OPTIONS:
            if eq and value.lower() not in _BOOL_WORDS:
                return f"{token!r}: --{option} is a switch (true or false), got {value!r}"
            if not eq and i + 1 < len(args) and args[i + 1].lower() in _BOOL_WORDS:
                i += 1
        elif option in VALUE_OPTIONS:
            if not eq:
                if i + 1 >= len(args):
                    return f"{token!r}: needs a value"
                i += 1
                value = args[i]
            if value.startswith("-") and not _NUMBER.match(value):
                return f"{token!r}: its value {value!r} looks like an option"
        else:
            return (f"{token!r}: not an allowed netconvert option (only options that shape the "
                    "network; none that names an input, output, log or configuration file)")
        i += 1
    return None
