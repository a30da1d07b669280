"""References that see what no benchmark controller sees: flown beside the contenders, shown apart."""
