"""``ros2 run robcutt_bringup bench_bag_compression BAG``: the recorder's chunk compression.

    bench_bag_compression BAG [--repeat 3]

Writes every message of a recorded bag (``bringup --record``) again with the
recorder's ``BagWriter``, once per chunk compression (none, lz4, zstd), at the default
chunk size and with a flush every 0.5 s of the run (the recorder's ``flush_period``),
and prints the CPU time of the writes, flushes and close per recorded second of the run
(best of ``--repeat``; the topics' registration, once per topic, is not timed) and the
file size; ``doc/bags.md`` says which the recorder uses, from these figures. The table goes to
``doc/results/bench_bag_compression.md``.
"""
from __future__ import annotations

import os
import sys
import tempfile
import time

from mcap.reader import make_reader

from robcutt_bringup.bench.compare import table, write_results
from robcutt_bringup.recording.bag_writer import BagWriter
from robcutt_bringup.recording.reader import bag_file
from robcutt_bringup.run import cli_options as cli

FLUSH_PERIOD_NS = 500_000_000   # [ns] the recorder's default flush_period


def _messages(bag: str) -> tuple:
    with open(bag_file(bag), 'rb') as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        channels = {c.id: (c.topic, summary.schemas[c.schema_id].name)
                    for c in summary.channels.values()}
        msgs = [(channels[m.channel_id][0], m.data, m.log_time, m.publish_time)
                for _, _, m in reader.iter_messages(log_time_order=True)]
    return channels, msgs


def write_once(channels: dict, msgs: list, compression: str) -> tuple:
    """Write the messages once; (CPU seconds, bytes)."""
    folder = os.path.join(tempfile.mkdtemp(prefix='robcutt-compression-'), 'bag')
    bag = BagWriter(folder, compression=compression).open()
    for topic, type_name in channels.values():      # once per topic: not timed
        bag.add_topic(topic, type_name, '')
    t0 = time.process_time()
    next_flush = msgs[0][2] + FLUSH_PERIOD_NS if msgs else 0
    for topic, data, log_time, publish_time in msgs:
        bag.write(topic, data, log_time, publish_time)
        if log_time >= next_flush:
            bag.flush()
            next_flush = log_time + FLUSH_PERIOD_NS
    bag.close()
    return time.process_time() - t0, os.path.getsize(bag.file_path)


def main(argv=None) -> int:
    parser = cli.parser('bench_bag_compression', __doc__.splitlines()[0],
                        cli.BENCH_EXIT_CODES)
    parser.add_argument('bag', nargs='?', help='a recorded bag folder (required)')
    parser.add_argument('--repeat', type=cli.positive_int, default=3)
    args = parser.parse_args(argv)
    if args.bag is None:            # flags first: a bad flag is named before a missing BAG
        parser.error('the following arguments are required: bag')
    try:
        channels, msgs = _messages(args.bag)
    except (OSError, ValueError) as exc:
        print(f'bench_bag_compression: {args.bag}: {exc}', file=sys.stderr)
        return 2
    if len(msgs) < 2:
        print(f'bench_bag_compression: {args.bag}: fewer than 2 messages', file=sys.stderr)
        return 2
    seconds = (msgs[-1][2] - msgs[0][2]) * 1e-9
    raw = sum(len(m[1]) for m in msgs)
    columns = []
    for compression in ('none', 'lz4', 'zstd'):
        runs = [write_once(channels, msgs, compression) for _ in range(args.repeat)]
        cpu = min(r[0] for r in runs)
        columns.append((compression, {'cpu_ms_per_s': 1e3 * cpu / seconds,
                                      'cpu_pct': 100.0 * cpu / seconds,
                                      'mib': runs[0][1] / 2 ** 20,
                                      'ratio': raw / runs[0][1]}))
    text = (f'{len(msgs)} messages ({raw / 2 ** 20:.2f} MiB of CDR) over {seconds:.1f} s '
            f'of the recorded run, written again per compression (best of {args.repeat})'
            '\n\n' + table(columns, [
                ('CPU per second of the run [ms]', 'cpu_ms_per_s', '.2f'),
                ("CPU, % of a core at the run's rate", 'cpu_pct', '.3f'),
                ('file [MiB]', 'mib', '.2f'), ('CDR bytes / file bytes', 'ratio', '.2f')]))
    print(text)
    write_results('bench_bag_compression', "The recorder's chunk compression", text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
