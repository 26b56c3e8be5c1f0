#pragma once

#include <numeric>
#include <vector>

namespace hottear::micro
{
  /** Disjoint sets over 0..n-1 with path halving and union by size. */
  class UnionFind
  {
  public:
    explicit UnionFind(const unsigned n = 0)
      : parent(n)
      , size(n, 1)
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
      if (size[a] < size[b])
        std::swap(a, b);
      parent[b] = a;
      size[a] += size[b];
      return true;
    }

    unsigned
    n_elements() const
    {
      return static_cast<unsigned>(parent.size());
    }

  private:
    std::vector<unsigned> parent;
    std::vector<unsigned> size;
  };
} // namespace hottear::micro
