# a tree file with nothing in it
# really nothing
