#include <micro/base/box.h>

namespace hottear::micro
{
  std::string
  side_name(const Side s)
  {
    switch (s)
    {
    case Side::left:
      return "left";
    case Side::right:
      return "right";
    case Side::bottom:
      return "bottom";
    case Side::top:
    default:
      return "top";
    }
  }

  Point
  outward_normal(const Side s)
  {
    switch (s)
    {
    case Side::left:
      return Point(-1, 0);
    case Side::right:
      return Point(1, 0);
    case Side::bottom:
      return Point(0, -1);
    case Side::top:
    default:
      return Point(0, 1);
    }
  }
} // namespace hottear::micro
