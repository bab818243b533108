// Prints librcsc's FormationDT triangulation of a formation file and its getPosition answers
// for query points read from stdin (see make_formation_reference.py). Test-data generator only.
#include <rcsc/formation/formation_dt.h>
#include <fstream>
#include <iostream>
#include <cstdio>
using namespace rcsc;
int main(int argc, char** argv){
  std::ifstream fin(argv[1]);
  FormationDT f;
  if(!f.read(fin)){ std::cerr<<"read failed\n"; return 1;}
  const DelaunayTriangulation & t = f.triangulation();
  printf("V %d\n", (int)t.vertices().size());
  for (auto it = t.triangles().begin(); it != t.triangles().end(); ++it){
    printf("T %d %d %d %d\n", it->first, it->second->vertex(0)->id(), it->second->vertex(1)->id(), it->second->vertex(2)->id());
  }
  // queries from stdin
  double x,y;
  while (std::cin >> x >> y){
    printf("Q %.17g %.17g", x, y);
    for(int u=1;u<=11;++u){ Vector2D p = f.getPosition(u, Vector2D(x,y)); printf(" %.17g %.17g", p.x, p.y);} printf("\n");
  }
  return 0;
}
