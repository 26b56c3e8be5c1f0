#pragma once

#include <numeric>
#include <vector>

namespace hottear::micro
{
  /**
   * Disjoint sets over 0..n-1 whose representative is always the smallest
   * element of its set. The representative then does not depend on the
   * order of the unions (CGAL's edge iterators visit edges in an order that
   * depends on memory addresses), which keeps results bit-reproducible.
   * Path halving keeps finds short.
   */
  class UnionFind
  {
  public:
    explicit UnionFind(const unsigned n = 0) : parent(n)
    {
      std::iota(parent.begin(), parent.end(), 0u);
    }

    unsigned
    find(unsigned x)
    {
      while (parent[x] != x)
      {
        parent[x] = parent[parent[x]];
        x         = parent[x];
      }
      return x;
    }

    /** Joins the sets of @p a and @p b; returns false if they were joined already. */
    bool
    unite(unsigned a, unsigned b)
    {
      a = find(a);
      b = find(b);
      if (a == b)
        return false;
      if (b < a)
        std::swap(a, b);
      parent[b] = a;
      return true;
    }

    unsigned
    n_elements() const
    {
      return static_cast<unsigned>(parent.size());
    }

  private:
    std::vector<unsigned> parent;
  };
} // namespace hottear::micro
