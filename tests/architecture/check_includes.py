#!/usr/bin/env python3
"""The layout's rules, checked on every source file (docs/architecture.md):

1. Every quoted include is written from the one root: "storage/study_db.hpp", a file
   that exists under the project's top folder (or proto/vivfarm.pb.h, generated).
2. A header under a room's internal/ folder is included only from that room (and its
   tests): solver/deck/internal/deck_parse.hpp from solver/..., tests/solver/... .
3. A room includes only the rooms below it (ALLOWED below). The solver's own folders are
   rooms of their own, with their own order.

Prints every breach and exits 1 if there is any.
"""
import os
import re
import subprocess
import sys

# Who may include whom: a room includes itself and the rooms listed. Rooms not listed
# (cli, bench, tests, tools) may include any room, but still only public headers of
# rooms not their own (tests may reach the internal headers of the room they test).
ALLOWED = {
    'base': set(),
    'proto': {'base'},
    'solver': {'base'},
    'study': {'base', 'solver'},
    'storage': {'base', 'study', 'solver'},
    'results': {'base', 'storage', 'study', 'solver'},
    'analysis': {'base'},  # spectra of series; cli and report (not listed) include it
    'coordinator': {'base', 'proto', 'storage', 'results', 'study', 'solver'},
    'worker': {'base', 'proto', 'study', 'solver'},
    'launch': {'base', 'storage', 'results', 'study', 'solver', 'coordinator', 'worker'},
    # The report reads a study (storage read-only, results), re-runs cases (study, solver) and
    # draws spectra with analysis/.
    'report': {'base', 'solver', 'study', 'storage', 'results', 'analysis'},
    # The live page reads the study as `status` does: the database read-only, and the
    # coordinator through its status socket only (ONLY_HEADERS), never its internals.
    'web': {'base', 'proto', 'storage', 'results', 'study', 'coordinator'},
}
# Rooms a room may reach through the named headers only.
ONLY_HEADERS = {
    ('web', 'coordinator'): {'coordinator/status_client.hpp'},
}
# Inside the solver, from the ground up.
SOLVER_ALLOWED = {
    'deck': set(),
    'current': {'deck'},
    'model': {'deck', 'current'},
    'physics': {'model', 'current', 'deck'},
    'integrate': {'physics', 'model'},
    'metrics': {'physics', 'model'},
    'run': {'integrate', 'physics', 'model', 'metrics', 'current', 'deck'},
    # The run's observers (run::StepObserver): output hangs on the run, never the reverse.
    'output': {'physics', 'model', 'metrics', 'deck', 'run'},
}
GENERATED = {'proto/vivfarm.pb.h', 'base/version.hpp'}


def room_of(path):
    parts = path.split('/')
    if parts[0] == 'tests' and len(parts) > 2:
        return 'tests', parts[1]
    return parts[0], (parts[1] if len(parts) > 2 else '')


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.getcwd()
    files = subprocess.run(['git', '-C', root, 'ls-files', '*.cpp', '*.hpp', '*.h'],
                           capture_output=True, text=True, check=True).stdout.split()
    breaches = []
    for f in files:
        room, sub = room_of(f)
        with open(os.path.join(root, f), encoding='utf-8') as text:
            lines = text.read().splitlines()
        for n, line in enumerate(lines, 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            inc = m.group(1)
            where = f'{f}:{n}: "{inc}"'
            if inc not in GENERATED and not os.path.isfile(os.path.join(root, inc)):
                breaches.append(f'{where} is not a path from the project root')
                continue
            target_room, target_sub = room_of(inc)
            if '/internal/' in inc:
                owner = inc.split('/internal/')[0].split('/')[0]
                if room != owner and not (room == 'tests' and sub == owner):
                    breaches.append(f'{where} is private to {owner}/')
            if room in ALLOWED and target_room != room and target_room not in ALLOWED[room]:
                breaches.append(f'{where}: {room}/ may not include {target_room}/')
            elif inc not in ONLY_HEADERS.get((room, target_room), {inc}):
                breaches.append(f'{where}: {room}/ may include only '
                                f'{", ".join(sorted(ONLY_HEADERS[(room, target_room)]))} of {target_room}/')
            if room == 'solver' and target_room == 'solver' and sub != target_sub:
                if target_sub not in SOLVER_ALLOWED.get(sub, set()):
                    breaches.append(f'{where}: solver/{sub}/ may not include solver/{target_sub}/')
    for b in breaches:
        print(b)
    print(f'{len(files)} files checked, {len(breaches)} breaches')
    return 1 if breaches else 0


if __name__ == '__main__':
    sys.exit(main())
