"""The analysis scripts' argument parser: bad arguments end with one line on stderr naming the problem, and exit
status 2 (the project's rule for bad input), instead of argparse's usage block."""
import argparse
import sys


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):
        print("%s: %s (see --help)" % (self.prog, message), file=sys.stderr)
        sys.exit(2)
